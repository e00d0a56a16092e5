#!/usr/bin/env bash
# Issue 14, item 3: abcm_tracker_node on loopback. Starts its own ROS master (rosmaster on a
# free local port, ROS_HOME and ROS_LOG_DIR in a temporary folder) and the node from its launch
# file (roslaunch), plays a simulated `lift` bag (abcm sim --rosbag) in lockstep with
# abcm_bag_check and checks the published openings against the bag's ground truth: their mean
# boundary error must be that of `abcm track` on the same frames (within TOL mm), every frame
# must be answered, the state messages must agree with the markers. Three times: from the
# PointCloud2 without a grasp (abcm track's default), with the hand's tf frame as the grasp
# (abcm track --grasp known), and from the depth Image + CameraInfo without a grasp.
# Prints the node's rate (frames/s, transport included). The master, roslaunch and the node
# are stopped on every exit. Exit 77 (CTest: skipped) when the ROS tools are not installed.
#   tests/ros/node_loopback.sh ABCM_BINARY ABCM_BAG_CHECK PACKAGE_DIR
# Environment: ABCM_ROS_TEST_FRAMES (default 60), ABCM_ROS_TEST_SEED (default 3),
#   ABCM_ROS_TEST_TOL (mm, default 0.1).
set -euo pipefail
abcm=${1:?usage: node_loopback.sh ABCM_BINARY ABCM_BAG_CHECK PACKAGE_DIR}
check=${2:?usage: node_loopback.sh ABCM_BINARY ABCM_BAG_CHECK PACKAGE_DIR}
package=${3:?usage: node_loopback.sh ABCM_BINARY ABCM_BAG_CHECK PACKAGE_DIR}
frames=${ABCM_ROS_TEST_FRAMES:-60}
seed=${ABCM_ROS_TEST_SEED:-3}
tol=${ABCM_ROS_TEST_TOL:-0.1}
for tool in roslaunch rosmaster python3; do
  if ! command -v "$tool" >/dev/null 2>&1; then
    echo "SKIP: $tool not found (Debian: python3-roslaunch python3-rosmaster rosout; .ci/install-deps)"
    exit 77
  fi
done

work=$(mktemp -d "${TMPDIR:-/tmp}/abcm_ros_loopback_XXXXXX")
launch_pid="" master_pid="" node_pid=""
# ros_pid NAME: the pid of the ROS node NAME (from the master and the node's XML-RPC API), or
# nothing; master: the master's pid
ros_pid() {
  python3 - "$1" <<'PY' 2>/dev/null || true
import os, sys, xmlrpc.client
master = xmlrpc.client.ServerProxy(os.environ["ROS_MASTER_URI"])
if sys.argv[1] == "master":
    print(master.getPid("/node_loopback")[2])
else:
    code, _, uri = master.lookupNode("/node_loopback", sys.argv[1])
    if code == 1:
        print(xmlrpc.client.ServerProxy(uri).getPid("/node_loopback")[2])
PY
}
# stop_group PID: SIGTERM to the leader (roslaunch stops its node on it; a background job
# ignores SIGINT until roslaunch installs its handler), then, after at most 10 s, SIGKILL to
# whatever is left of its process group (each is started with setsid)
stop_group() {
  [ -n "$1" ] || return 0
  kill -TERM "$1" 2>/dev/null || true
  for _ in $(seq 100); do kill -0 "$1" 2>/dev/null || break; sleep 0.1; done
  kill -KILL -- "-$1" 2>/dev/null || true
}
# stop_node: stops roslaunch and, if it is still registered with the master (roslaunch was
# stopped before it could stop it; roslaunch runs it in a session of its own), the node
stop_node() {
  [ -n "$launch_pid" ] || return 0
  stop_group "$launch_pid"
  launch_pid=""
  node_pid=$(ros_pid /abcm_tracker)
  if [ -n "$node_pid" ]; then
    kill -TERM "$node_pid" 2>/dev/null || true
    for _ in $(seq 50); do kill -0 "$node_pid" 2>/dev/null || break; sleep 0.1; done
    kill -KILL "$node_pid" 2>/dev/null || true
  fi
}
cleanup() {
  local rc=$?
  stop_node
  stop_group "$master_pid"
  if [ $rc -ne 0 ] && [ -f "$work/launch.log" ]; then
    echo "--- roslaunch log (last 30 lines)"; tail -30 "$work/launch.log"
  fi
  rm -rf "$work"
  exit $rc
}
trap cleanup EXIT
trap 'exit 130' INT TERM

port=$(python3 -c 'import socket; s = socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])')
export ROS_MASTER_URI="http://127.0.0.1:$port" ROS_HOSTNAME=127.0.0.1
export ROS_HOME="$work/ros_home" ROS_LOG_DIR="$work/ros_log" ROS_PACKAGE_PATH="$package"
export PYTHONUNBUFFERED=1
unset ROS_IP

# the bag (frames 0..N), the model (the truth of frame 0) and the references (frames 1..N)
t0=$(date +%s.%N)
"$abcm" sim --garment pants --scenario lift --seed "$seed" --frames $((frames + 1)) \
  --rosbag "$work/lift.bag" >"$work/sim.log"
"$abcm" sim --garment pants --scenario lift --seed "$seed" --frames 1 --out "$work/model" \
  >/dev/null
# the node runs the tracker alone: its reference has no cloth prior (abcm track turns it on
# with a known grasp)
for grasp in unknown known; do
  "$abcm" track --garment pants --scenario lift --seed "$seed" --frames "$frames" \
    --grasp $grasp --cloth-prior off --out "$work/metrics_$grasp.json" >"$work/track_$grasp.log"
done
t1=$(date +%s.%N)
echo "ok   bag of $((frames + 1)) frames ($(du -m "$work/lift.bag" | cut -f1) MB), model and abcm track references"

# the master, then (once it answers: Debian's roslaunch --wait hangs) the node from the launch
# file
setsid rosmaster --core -p "$port" </dev/null >"$work/master.log" 2>&1 &
master_pid=$!
for _ in $(seq 200); do [ -n "$(ros_pid master)" ] && break; sleep 0.1; done
[ -n "$(ros_pid master)" ] || { echo "FAIL: the master did not start"; cat "$work/master.log"; exit 1; }

# run_node GRASP LAUNCH_ARGS...: a fresh node from the launch file, the bag played through
# it, its openings checked against the truth and `abcm track --grasp GRASP`
run_node() {
  local grasp=$1
  shift
  setsid roslaunch abcm abcm_tracker.launch model:="$work/model/ground_truth.json" \
    use_mask:=true "$@" </dev/null >"$work/launch.log" 2>&1 &
  launch_pid=$!
  echo "---  abcm track --grasp $grasp: $(grep '^summary' "$work/track_$grasp.log")"
  "$check" --bag "$work/lift.bag" --mask --reference "$work/metrics_$grasp.json" \
    --tolerance-mm "$tol" --timeout 30 | tee "$work/check.log"
  grep -q "tracked openings received, 0 missing" "$work/check.log" ||
    { echo "FAIL: the node did not answer every frame"; exit 1; }
  stop_node
}
# the tracker alone (a human hand), then with the hand's tf frame as the grasp (a robot's
# gripper: abcm track --grasp known); the tf of a frame may reach the node after its cloud,
# so the callback waits for it up to 0.1 s (frames 1-9: no hand frame yet, each waits)
run_node unknown
run_node known grasp_frames:="[hand]" grasp_wait:=0.1
run_node unknown input:=depth
t2=$(date +%s.%N)
echo "ok   node matches abcm track on $frames frames: cloud, cloud with the grasp from tf, depth image; bag and references $(awk "BEGIN { printf \"%.1f\", $t1 - $t0 }") s, master, nodes and checks $(awk "BEGIN { printf \"%.1f\", $t2 - $t1 }") s"

#!/usr/bin/python3
# SPDX-License-Identifier: BSD-3-Clause
"""Tracking a simulated lift from Python, notebook style (cells marked `# %%`).

A pair of pants lies on the table; a hand grasps it, lifts it and moves it in front of a
simulated Kinect (scenario `lift`, Fig. 4 of the paper). We build a garment model from the
first frame's ground truth, track every opening with abcm.perception.Tracker in the organized
point clouds and plot the boundary error of each opening against the truth.

    python3 docs/python_lift.py lift.png                 # 120 frames, seed 1
    python3 docs/python_lift.py lift.png --frames 30 --check-cli build/release/examples/abcm

With --check-cli the same run is made by `abcm track --garment pants --scenario lift
--cloth-prior off` (the tracker alone, as here: the cloth prior and the seen hand are not
bound to Python yet) and the per-frame errors of both are compared (they must agree: both
run the same library code).
"""
# %% Imports. matplotlib without a display: the Agg backend writes files.
import argparse
import json
import os
import subprocess
import sys
import tempfile

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import abcm  # noqa: E402

parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
parser.add_argument("png", help="where to write the plot")
parser.add_argument("--frames", type=int, default=120, help="frames tracked after frame 0")
parser.add_argument("--seed", type=int, default=1, help="scenario seed")
parser.add_argument("--check-cli", metavar="ABCM", help="the abcm tool to compare against")
args = parser.parse_args()

# %% The simulated scene: the world of `abcm track --garment pants --scenario lift` (child
# size, black table, 2 cm mesh, Kinect noise, the hand rendered, the overhead camera).
scenario = abcm.sim.Scenario("pants", "lift", seed=args.seed)
frame = scenario.render()  # frame 0: the pants lie flat
print("camera intrinsics (fx, fy, cx, cy):", scenario.camera.intrinsics)
print("cloud", frame.cloud.shape, frame.cloud.dtype, "colour", frame.color.shape)

# %% The model: from frame 0's ground truth, 32 points per opening, the `constrained`
# parameters (k_s = 0.5, k_Pl = 0.85, d_Wr = 0.25, no stretching). In a real set-up it comes
# from abcm.init.initialise_rgbd(colour, depth, intrinsics) instead.
garment = frame.truth.garment(points=32, config="constrained")
names = garment.opening_names
print("openings:", names, "entry:", names[garment.entry_index])

# %% The tracker, with the camera's intrinsics, its pose in the table frame (p_table =
# R p_camera + t) and the table plane (weak edges near the table use their own thresholds).
settings = abcm.sim.tracker_settings(scenario.camera)
tracker = abcm.perception.Tracker(settings)

# %% The loop: step the simulation, hand the cloud (an (H, W, 3) array, viewed in place) and
# the mask of the hand (which may occlude, but is not garment) to the tracker, and measure
# each opening against the true loop (boundary error: mean of the two directed mean
# distances, in metres).
errors = np.zeros((args.frames, len(names)))
for f in range(args.frames):
    frame = scenario.step()
    diagnostics = tracker.track(garment, frame.cloud, mask=frame.hand_mask())
    for k, truth in enumerate(frame.truth.openings):
        errors[f, k] = 1000 * abcm.perception.boundary_error(
            garment.opening_points(k), truth.loop_table)

for k, name in enumerate(names):
    print(f"{name}: boundary error {errors[:, k].mean():.2f} mm mean, "
          f"{errors[:, k].max():.2f} mm max")
print(f"all openings: {errors.mean():.2f} mm mean, {errors.max():.2f} mm max")
# the relative opening size S (Eq. 26) of the entry opening at the end: S > 0.5 is "open"
waist = garment.opening_points(garment.entry_index)
print(f"S of {names[garment.entry_index]} at the end: {abcm.relative_opening_size(waist):.3f}"
      f" (true {frame.truth.openings[garment.entry_index].opening_size:.3f})")

# %% The plot: boundary error per opening over the frames.
fig, ax = plt.subplots(figsize=(7, 3.5))
frames = np.arange(1, args.frames + 1)
for k, name in enumerate(names):
    ax.plot(frames, errors[:, k], label=f"{name} (mean {errors[:, k].mean():.1f} mm)")
ax.set_xlabel("frame (30 Hz)")
ax.set_ylabel("boundary error (mm)")
ax.set_title(f"pants, scenario lift, seed {args.seed}")
ax.grid(alpha=0.3)
ax.legend()
fig.tight_layout()
fig.savefig(args.png, dpi=100)
print("wrote", args.png)

# %% The same run by the command-line tool: its per-frame errors must be the same numbers.
if args.check_cli:
    with tempfile.TemporaryDirectory() as tmp:
        out = os.path.join(tmp, "metrics.json")
        subprocess.run([args.check_cli, "track", "--garment", "pants", "--scenario", "lift",
                        "--seed", str(args.seed), "--frames", str(args.frames),
                        "--cloth-prior", "off", "--out", out],
                       check=True, stdout=subprocess.DEVNULL)
        with open(out) as fh:
            cli = json.load(fh)
    cli_errors = np.array([[o["boundary_error_mm"] for o in fr["openings"]]
                           for fr in cli["frames"]])
    worst = np.abs(cli_errors - errors).max()
    print(f"abcm track: {cli['summary']['boundary_error_mm_mean']:.2f} mm mean; "
          f"largest per-frame difference to this script {worst:.2e} mm")
    if cli_errors.shape != errors.shape or worst > 1e-6:
        sys.exit("the Python run and abcm track differ")

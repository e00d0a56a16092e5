# SPDX-License-Identifier: BSD-3-Clause
"""The tracker from Python: (H, W, 3) clouds viewed in place, masks, errors, tracking quality."""
import numpy as np
import pytest

import abcm

P = abcm.perception


@pytest.mark.parametrize("dtype", [np.float32, np.float64])
def test_cloud_arrays_are_viewed_without_copy(dtype):
    a = np.random.default_rng(1).random((4, 5, 3)).astype(dtype)
    c = P.OrganizedCloud(a)
    assert not c.copied and c.array is a
    assert (c.width, c.height) == (5, 4)
    a[2, 3] = [1.0, 2.0, 3.0]  # the view reads the array's memory
    np.testing.assert_array_equal(c.point(3, 2), [1.0, 2.0, 3.0])
    wide = np.zeros((4, 5, 4), dtype)  # xyz + padding per pixel (like PCL's PointXYZ)
    wide[..., :3] = a
    v = P.OrganizedCloud(wide[..., :3])
    assert not v.copied
    np.testing.assert_array_equal(v.point(3, 2), [1.0, 2.0, 3.0])
    roi = P.OrganizedCloud(a[1:3, 2:5])  # a sub-window: row stride of the full image
    assert not roi.copied and (roi.width, roi.height) == (3, 2)
    np.testing.assert_array_equal(roi.point(1, 1), [1.0, 2.0, 3.0])
    fortran = np.asfortranarray(a)  # x, y, z not adjacent: copied
    assert P.OrganizedCloud(fortran).copied


def test_bad_clouds_and_masks_raise():
    with pytest.raises(ValueError, match=r"\(H, W, 3\)"):
        P.OrganizedCloud(np.zeros((4, 5)))
    with pytest.raises(TypeError, match="float32 or float64"):
        P.OrganizedCloud(np.zeros((4, 5, 3), dtype=np.uint16))
    tracker = P.Tracker()
    g = abcm.make_garment("pants")
    with pytest.raises(ValueError, match=r"mask: expected shape \(4, 5\)"):
        tracker.track(g, np.zeros((4, 5, 3)), mask=np.zeros((5, 4), np.uint8))
    with pytest.raises(TypeError, match="uint8 or bool"):
        tracker.track(g, np.zeros((4, 5, 3)), mask=np.zeros((4, 5)))
    s = P.TrackerSettings()
    with pytest.raises(ValueError, match="intrinsics"):
        s.intrinsics = (0, 525, 319.5, 239.5)
    s.voronoi_gain = 2.0
    with pytest.raises(ValueError, match="bad settings"):
        P.Tracker(s)
    s = P.TrackerSettings()
    assert s.voronoi_shell == pytest.approx(0.004)
    s.voronoi_shell = -0.001
    with pytest.raises(ValueError, match="bad settings"):
        P.Tracker(s)
    s = P.TrackerSettings()
    assert s.min_in_view_fraction == pytest.approx(0.5)
    s.min_in_view_fraction = 1.5
    with pytest.raises(ValueError, match="bad settings"):
        P.Tracker(s)


def run_lift(frames, dtype, scenario="lift"):
    sc = abcm.sim.Scenario("pants", scenario, seed=3)
    garment = sc.render().truth.garment()
    tracker = P.Tracker(abcm.sim.tracker_settings(sc.camera))
    errors = []
    for _ in range(frames):
        f = sc.step()
        d = tracker.track(garment, f.cloud.astype(dtype, copy=False), mask=f.hand_mask() > 0)
        assert len(d.openings) == 3 and d.edge_pixels > 0
        errors.append([P.boundary_error(garment.opening_points(k), o.loop_table)
                       for k, o in enumerate(f.truth.openings)])
    return np.array(errors)


def test_tracking_a_lift_with_float_and_double_clouds():
    e64 = run_lift(12, np.float64)
    e32 = run_lift(12, np.float32)
    assert e64.mean() < 0.008 and e32.mean() < 0.008  # metres
    assert np.abs(e64 - e32).max() < 0.002  # float data, same tracking


def test_tracking_beats_a_model_left_behind():
    sc = abcm.sim.Scenario("pants", "lift", seed=3)
    still = sc.render().truth.garment()
    tracked = run_lift(40, np.float64)
    for _ in range(40):
        f = sc.step()
    left = np.mean([P.boundary_error(still.opening_points(k), o.loop_table)
                    for k, o in enumerate(f.truth.openings)])
    assert tracked[-1].mean() < 0.5 * left


def test_metrics():
    t = np.linspace(0, 2 * np.pi, 40, endpoint=False)
    loop = np.stack([np.cos(t), np.sin(t), 0 * t], axis=1) * 0.1
    assert P.boundary_error(loop, loop) == pytest.approx(0, abs=1e-12)
    assert P.boundary_error(loop + [0, 0, 0.01], loop) == pytest.approx(0.01, rel=1e-9)
    assert P.edge_coverage(loop, loop[:10], 0.005) == pytest.approx(10 / 40)
    assert P.edge_coverage(loop, np.zeros((0, 3)), 0.01) == 0

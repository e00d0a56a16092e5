# SPDX-License-Identifier: BSD-3-Clause
"""The simulation from Python: deterministic scenarios, frames as views, ground truth."""
import numpy as np
import pytest

import abcm


def test_scenarios_are_deterministic_and_frames_are_views():
    a = abcm.sim.Scenario("t_shirt", "lift", seed=5)
    b = abcm.sim.Scenario("t_shirt", "lift", seed=5)
    for _ in range(3):
        fa, fb = a.step(), b.step()
    np.testing.assert_array_equal(fa.cloud, fb.cloud)
    assert fa.index == 3 and a.frame_index == 3
    W, H = a.camera.size
    assert fa.cloud.shape == (H, W, 3) and fa.cloud.dtype == np.float64
    assert fa.depth.shape == (H, W) and fa.depth.dtype == np.float32
    assert fa.color.shape == (H, W, 3) and fa.color.dtype == np.uint8
    assert fa.label.shape == (H, W)
    assert fa.cloud.base is not None  # a view of the frame's memory
    # the cloud is the depth back-projected: z equals the depth image
    both = np.isfinite(fa.depth)
    np.testing.assert_allclose(fa.cloud[..., 2][both], fa.depth[both], rtol=1e-6)
    mask = fa.hand_mask()
    assert mask.shape == (H, W) and mask.any()
    np.testing.assert_array_equal(mask > 0, fa.label == 3)
    c = abcm.sim.Scenario("t_shirt", "lift", seed=6).step()
    assert not np.array_equal(np.nan_to_num(c.cloud), np.nan_to_num(fa.cloud))


def test_ground_truth_of_a_flat_garment():
    sc = abcm.sim.Scenario("pants", "flat", seed=1, noise=False, show_hand=False)
    f = sc.render()
    t = f.truth
    assert t.category == "pants" and t.flat and not t.grasped
    names = [o.name for o in t.openings]
    assert names == ["waist", "left_leg", "right_leg"]
    assert sum(o.entry for o in t.openings) == 1 and t.openings[0].entry
    for o in t.openings:
        assert o.opening_size == pytest.approx(abcm.relative_opening_size(o.loop_table))
        cam = sc.camera
        np.testing.assert_allclose(cam.to_table(o.loop_camera), o.loop_table, atol=1e-9)
        assert o.loop_image.shape == (len(o.loop_table), 2)
        assert o.visible.dtype == bool
    assert set(t.skeleton_branches) == set(names)
    g = t.garment(points=20)
    assert g.opening_names == names and g.opening_points(0).shape == (20, 3)
    for k, o in enumerate(t.openings):  # the model starts on the truth
        assert abcm.perception.boundary_error(g.opening_points(k), o.loop_table) < 0.002
    assert len(t.geometry().openings) == 3


def test_templates_and_errors():
    assert "pants" in abcm.sim.garment_categories()
    assert "lift" in abcm.sim.scenario_names()
    tpl = abcm.sim.load_shipped_template("pants", "adult")
    assert tpl.category == "pants" and tpl.size == "adult"
    assert tpl.outline.shape[1] == 2 and tpl.entry_opening == "waist"
    with pytest.raises(abcm.IoError, match="pants_giant"):
        abcm.sim.load_shipped_template("pants", "giant")
    with pytest.raises(ValueError, match="unknown scenario 'jump'"):
        abcm.sim.Scenario("pants", "jump")
    with pytest.raises(ValueError, match="unknown camera"):
        abcm.sim.Scenario("pants", "lift", camera="ceiling")
    with pytest.raises(ValueError, match="unknown --config"):
        abcm.sim.Scenario("pants", "flat").render().truth.garment(config="loose")

# SPDX-License-Identifier: BSD-3-Clause
"""RGB-D initialisation from numpy colour and depth arrays (simulated flat garments)."""
import numpy as np
import pytest

import abcm


def flat_frame(category):
    sc = abcm.sim.Scenario(category, "flat", seed=1)
    return sc, sc.render()


@pytest.mark.parametrize("category", ["pants", "t_shirt"])
def test_initialise_from_colour_and_depth(category):
    sc, f = flat_frame(category)
    K = sc.camera.intrinsics
    priors = abcm.init.shipped_priors("child")
    metres = f.depth  # float32 metres, NaN = missing
    r = abcm.init.initialise_rgbd(f.color, metres, K, priors=priors)
    assert r.metric and r.category == category
    assert not r.touches_border  # the flat scene's garment lies inside the image
    assert len(r.scores) == len(priors)
    # the table frame agrees with the simulation's: heights of the cloud points
    R, t = r.table_from_camera_rotation, r.table_from_camera_translation
    pts = f.cloud[::40, ::40].reshape(-1, 3)
    pts = pts[np.isfinite(pts).all(axis=1)]
    h_init = (pts @ R.T + t)[:, 2]
    h_sim = sc.camera.to_table(pts)[:, 2]
    assert np.abs(h_init - h_sim).max() < 0.004
    g = r.garment()
    assert g.opening_count == len(f.truth.openings)
    # the same from 16-bit millimetres and from BGR colour
    mm = np.where(np.isfinite(metres), np.round(metres * 1000), 0).astype(np.uint16)
    r16 = abcm.init.initialise_rgbd(np.ascontiguousarray(f.color[..., ::-1]), mm, K, bgr=True,
                                    priors=priors)
    assert r16.category == category
    assert r16.mask.shape == metres.shape and r16.mask.dtype == bool
    assert (r16.mask != r.mask).mean() < 0.01


def test_colour_only_and_bad_input():
    sc, f = flat_frame("pants")
    r = abcm.init.initialise_rgbd(f.color, priors=abcm.init.shipped_priors("child"))
    assert not r.metric and r.category == "pants"
    with pytest.raises(RuntimeError, match="needs a depth image"):
        r.garment()
    with pytest.raises(TypeError, match="uint8"):
        abcm.init.initialise_rgbd(f.color.astype(np.float32))
    with pytest.raises(ValueError, match=r"\(H, W, 3\)"):
        abcm.init.initialise_rgbd(f.color[..., 0])
    with pytest.raises(ValueError, match="not registered"):
        abcm.init.initialise_rgbd(f.color, f.depth[:100])
    with pytest.raises(TypeError, match="uint16"):
        abcm.init.initialise_rgbd(f.color, np.zeros(f.depth.shape, np.int8))
    with pytest.raises(ValueError, match="intrinsics"):
        abcm.init.initialise_rgbd(f.color, f.depth, (0, 0, 1, 1))
    with pytest.raises(ValueError, match="priors: empty"):
        abcm.init.initialise_rgbd(f.color, f.depth, priors=[])
    # a view with a row stride: read in place, same result
    wide = np.zeros((f.color.shape[0], f.color.shape[1] + 8, 3), np.uint8)
    wide[:, :-8] = f.color
    rw = abcm.init.initialise_rgbd(wide[:, :-8], priors=abcm.init.shipped_priors("child"))
    assert rw.category == "pants" and np.array_equal(rw.mask, r.mask)

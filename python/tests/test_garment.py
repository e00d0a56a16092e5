# SPDX-License-Identifier: BSD-3-Clause
"""Garment models from Python: factories, geometry in and out, views of the model's points."""
import numpy as np
import pytest

import abcm

OPENINGS = {"leg_warmer": 2, "pants": 3, "shorts": 3, "skirt": 2, "t_shirt": 4, "sweater": 4,
            "cap": 1}


@pytest.mark.parametrize("category", sorted(OPENINGS))
def test_factories_build_every_category(category):
    g = abcm.make_garment(category, points_per_opening=24)
    assert g.category.label == category
    assert g.opening_count == OPENINGS[category]
    assert len(g.opening_names) == OPENINGS[category]
    for k in range(g.opening_count):
        P = g.opening_points(k)
        assert P.shape == (24, 3)
        assert 0.2 < abcm.relative_opening_size(P) <= 1.0
        assert abs(abcm.writhe(P)) < 0.25
    assert g.max_violation() < 1e-9
    geo = abcm.default_garment_geometry(getattr(abcm.GarmentCategory, category.upper()))
    assert geo.opening_names == g.opening_names


def test_opening_points_are_writable_views_and_solve_restores_the_shape():
    g = abcm.make_garment("pants")
    before = g.opening_points(0).copy()
    view = g.opening_points(0)
    assert view.base is not None and view.flags.writeable
    view[5] += np.array([0.0, 0.0, 0.05])  # pull one point up by 5 cm
    assert g.positions[5, 2] == pytest.approx(before[5, 2] + 0.05)  # the same memory
    assert g.max_violation() > 1e-3
    stats = g.solve(iterations=50)
    assert stats.max_violation_after < stats.max_violation_before
    lengths = np.linalg.norm(np.roll(view, -1, axis=0) - view, axis=1)
    rest = np.linalg.norm(np.roll(before, -1, axis=0) - before, axis=1)
    np.testing.assert_allclose(lengths, rest, atol=2e-3)
    del g  # the view keeps the garment's memory alive
    assert np.isfinite(view).all()


def test_geometry_round_trip_and_parameters():
    g = abcm.make_garment("skirt")
    geo = g.geometry()
    openings = [(name, pts + 0.1) for name, pts in geo.openings]  # shifted by 10 cm
    moved = abcm.GarmentGeometry("skirt", openings, [b + 0.1 for b in geo.branches],
                                 geo.center + 0.1, entry=geo.entry)
    params = abcm.GarmentParameters()
    params.abcm.stretch_tolerance = 0.5
    params.abcm.planarity = 0.5
    h = abcm.Garment(moved, params)
    assert h.parameters.abcm.stretch_tolerance == 0.5
    np.testing.assert_allclose(h.center(), g.center() + 0.1, atol=1e-12)
    np.testing.assert_allclose(h.opening_center(0), g.opening_center(0) + 0.1, atol=1e-12)
    # (3, n) loops are accepted too
    again = abcm.GarmentGeometry("skirt", [(n, p.T) for n, p in openings],
                                 [b.T for b in moved.branches], moved.center)
    np.testing.assert_allclose(abcm.Garment(again).positions, h.positions)
    assert h.find_opening(h.opening_names[1]) == 1
    with pytest.raises(KeyError):
        h.find_opening("collar")


def test_grasp_holds_points():
    g = abcm.make_garment("pants")
    p = g.opening_points(0)[3].copy()
    held = g.grasp_near(0, p, np.eye(3), [0, 0, 0])
    assert held and g.holds(0)
    g.set_grasp_pose(0, np.eye(3), [0, 0, 0.1])
    g.solve(iterations=30)
    assert g.positions[held[0], 2] == pytest.approx(p[2] + 0.1, abs=1e-6)
    g.release(0)
    assert not g.holds(0)
    # from a side: the fingers take the layer facing them, a non-finite side is refused
    assert g.grasp_near(1, p, np.eye(3), p, facing=[0, 0, 1])
    with pytest.raises(ValueError):
        g.grasp_near(2, p, np.eye(3), p, facing=[np.nan, 0, 1])


def test_bad_geometry_raises():
    geo = abcm.make_garment("cap").geometry()
    name, loop = geo.openings[0]
    bad = loop.copy()
    bad[0, 0] = np.nan
    with pytest.raises(ValueError, match="NaN"):
        abcm.GarmentGeometry("cap", [(name, bad)], geo.branches, geo.center)
    with pytest.raises(ValueError, match="at least 3 points"):
        abcm.GarmentGeometry("cap", [(name, loop[:2])], geo.branches, geo.center)
    with pytest.raises(ValueError, match="unknown garment category 'hat'"):
        abcm.make_garment("hat")
    with pytest.raises(ValueError, match="branch"):  # C++ check: one branch per opening
        abcm.Garment(abcm.GarmentGeometry("cap", [(name, loop)], [], geo.center))
    with pytest.raises(IndexError):
        abcm.make_garment("cap").opening_points(3)

# SPDX-License-Identifier: BSD-3-Clause
"""Core geometry and writhe from Python: both layouts, float32 and float64, views, errors."""
import math

import numpy as np
import pytest

import abcm


def circle(n=32, r=0.1, dtype=np.float64):
    t = np.arange(n) * 2 * np.pi / n
    return np.stack([r * np.cos(t), r * np.sin(t), np.zeros(n)], axis=1).astype(dtype)


def coil(n=200, turns=3, r=1.0, pitch=0.6):
    """A closed coil: a helix whose axis is bent round a circle (|writhe| > 0.5)."""
    t = np.arange(n) * 2 * np.pi / n
    R = 3.0
    x = (R + r * np.cos(turns * t)) * np.cos(t)
    y = (R + r * np.cos(turns * t)) * np.sin(t)
    z = pitch * r * np.sin(turns * t)
    return np.stack([x, y, z], axis=1)


def test_regular_polygon_measures_match_closed_forms():
    n, r = 32, 0.1
    P = circle(n, r)
    assert abcm.arc_length(P) == pytest.approx(2 * n * r * math.sin(math.pi / n), rel=1e-12)
    assert abcm.polygon_area(P) == pytest.approx(0.5 * n * r * r * math.sin(2 * math.pi / n))
    s = math.pi * math.cos(math.pi / n) / (n * math.sin(math.pi / n))
    assert abcm.relative_opening_size(P) == pytest.approx(s, rel=1e-12)
    np.testing.assert_allclose(abcm.polygon_normal(P) / np.linalg.norm(abcm.polygon_normal(P)),
                               [0, 0, 1], atol=1e-12)
    np.testing.assert_allclose(abcm.internal_angles(P), (n - 2) * math.pi / n, rtol=1e-12)
    point, normal, rms = abcm.best_fit_plane(P)
    np.testing.assert_allclose(point, 0, atol=1e-12)
    np.testing.assert_allclose(normal, [0, 0, 1], atol=1e-9)
    assert rms == pytest.approx(0, abs=1e-12)


@pytest.mark.parametrize("dtype", [np.float32, np.float64])
def test_layouts_and_views_give_the_same_values(dtype):
    P = coil().astype(dtype)
    ref = abcm.writhe(P.astype(np.float64))
    tol = 1e-4 if dtype == np.float32 else 1e-12
    assert abcm.writhe(P) == pytest.approx(ref, abs=tol)
    assert abcm.writhe(P.T) == pytest.approx(ref, abs=tol)  # (3, n), a transposed view
    assert abcm.writhe(np.ascontiguousarray(P.T)) == pytest.approx(ref, abs=tol)
    padded = np.zeros((P.shape[0], 5), dtype)  # every point in a wider row: strided view
    padded[:, 1:4] = P
    assert abcm.writhe(padded[:, 1:4]) == pytest.approx(ref, abs=tol)
    # negative strides (a reversed view): the writhe does not depend on the orientation
    assert abcm.writhe(P[::-1]) == pytest.approx(ref, abs=tol)
    assert abcm.writhe(P * np.array([1, 1, -1], dtype)) == pytest.approx(-ref, abs=tol)  # mirror
    assert abcm.writhe(P.tolist()) == pytest.approx(ref, abs=1e-4)  # lists are converted


def test_writhe_of_a_coil_agrees_with_calugareanu_white_fuller():
    P = coil()
    wr = abcm.writhe(P)
    assert abs(wr) > 0.5
    cwf = abcm.writhe_cwf(P)
    assert cwf.status == abcm.WritheStatus.OK
    assert cwf.writhe == pytest.approx(wr, abs=1e-9)
    res = abcm.writhe_with_status(P)
    assert res.defined and res.status == abcm.WritheStatus.OK
    assert res.value == pytest.approx(wr, abs=1e-12)
    assert abcm.writhe(circle()) == pytest.approx(0, abs=1e-12)


def test_writhe_gradient_matches_finite_differences():
    P = coil(n=40)
    G = abcm.writhe_gradient(P)
    assert G.shape == P.shape
    h = 1e-6
    for i in (0, 7, 23):
        for d in range(3):
            Q = P.copy()
            Q[i, d] += h
            R = P.copy()
            R[i, d] -= h
            fd = (abcm.writhe(Q) - abcm.writhe(R)) / (2 * h)
            assert G[i, d] == pytest.approx(fd, abs=1e-6)


def test_hopf_link_has_linking_number_one():
    A = circle(64, 1.0)
    B = np.stack([1 + np.cos(np.linspace(0, 2 * np.pi, 64, endpoint=False)),
                  np.zeros(64), np.sin(np.linspace(0, 2 * np.pi, 64, endpoint=False))], axis=1)
    value, residual = abcm.linking_number(A, B)
    assert abs(value) == 1 and residual < 0.05
    far = B + np.array([5.0, 0, 0])
    assert abcm.linking_number(A, far)[0] == 0
    assert abcm.gauss_linking_integral(A, B) == pytest.approx(value, abs=0.05)


def test_resample_closed_keeps_dtype_count_and_length():
    P = circle(100)
    Q = abcm.resample_closed(P, 32)
    assert Q.shape == (32, 3) and Q.dtype == np.float64
    assert abcm.resample_closed(P.astype(np.float32), 10).dtype == np.float32
    np.testing.assert_allclose(Q[0], P[0])
    steps = np.linalg.norm(np.roll(Q, -1, axis=0) - Q, axis=1)
    assert steps.std() < 1e-3 * steps.mean()


def test_bad_input_raises_clear_errors():
    with pytest.raises(TypeError, match="float32 or float64"):
        abcm.writhe(np.zeros((10, 3), dtype=np.complex128))
    with pytest.raises(TypeError, match="float32 or float64"):
        abcm.writhe(np.array([["a", "b", "c"]] * 4))
    with pytest.raises(ValueError, match=r"shape \(n, 3\) or \(3, n\)"):
        abcm.writhe(np.zeros((10, 4)))
    with pytest.raises(ValueError, match=r"shape \(n, 3\) or \(3, n\)"):
        abcm.arc_length(np.zeros(9))
    P = circle()
    P[3, 1] = np.nan
    with pytest.raises(ValueError, match="NaN"):
        abcm.writhe(P)
    with pytest.raises(ValueError, match="NaN"):
        abcm.relative_opening_size(P)
    assert abcm.writhe_with_status(P).status == abcm.WritheStatus.NON_FINITE
    with pytest.raises(ValueError, match="count"):
        abcm.resample_closed(circle(), 0)
    with pytest.raises(ValueError, match="at least 3 points"):
        abcm.internal_angles(circle()[:2])

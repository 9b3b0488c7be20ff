"""The least-squares fits of all regions at once: plane normals and quadric curvatures, region by region."""

from __future__ import annotations

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st
from numpy.typing import NDArray

from heapseg.perception.fits import Fits, fit_all, group_starts

SETTINGS = settings(max_examples=40, deadline=None)


def _grid(half: float, n: int = 15) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    u = np.linspace(-half, half, n)
    x, y = np.meshgrid(u, u)
    return x.ravel(), y.ravel()


def _plane(a: float, b: float, cx: float, cy: float) -> NDArray[np.float64]:
    x, y = _grid(0.04)
    return np.stack([x + cx, y + cy, a * x + b * y + 0.05])


def _barrel(radius: float, cx: float) -> NDArray[np.float64]:
    """The top of a cylinder lying along y, within 50 degrees of its crest."""
    x, y = _grid(radius * np.sin(np.radians(50)))
    return np.stack([x + cx, y, np.sqrt(radius**2 - x**2)])


def _fit(*regions: NDArray[np.float64]) -> Fits:
    pts = np.concatenate(regions, axis=1)
    counts = np.array([r.shape[1] for r in regions], np.intp)
    centroid = np.array([r.mean(axis=1) for r in regions])
    return fit_all(pts, counts, centroid, np.full(len(regions), 1.0), 150)


@SETTINGS
@given(a=st.floats(-0.5, 0.5), b=st.floats(-0.5, 0.5), cx=st.floats(-0.2, 0.2), cy=st.floats(-0.2, 0.2))
def test_a_plane_has_its_normal_and_no_curvature(a: float, b: float, cx: float, cy: float) -> None:
    fits = _fit(_plane(a, b, cx, cy))
    expected = np.array([-a, -b, 1.0]) / np.linalg.norm([-a, -b, 1.0])
    assert np.allclose(fits.normal[0], expected, atol=1e-6)
    assert fits.curvature[0] < 1e-3


@SETTINGS
@given(radius=st.floats(0.015, 0.05), cx=st.floats(-0.2, 0.2))
def test_a_barrel_reads_about_one_over_its_radius(radius: float, cx: float) -> None:
    fits = _fit(_barrel(radius, cx))
    assert 0.8 / radius <= fits.curvature[0] <= 1.5 / radius
    assert fits.normal[0][2] > 0.99  # the crest's plane is level


@SETTINGS
@given(a=st.floats(-0.5, 0.5), radius=st.floats(0.015, 0.05))
def test_regions_fitted_together_are_fitted_as_if_alone(a: float, radius: float) -> None:
    plane, barrel = _plane(a, 0.1, 0.1, 0.0), _barrel(radius, -0.1)
    together, alone = _fit(plane, barrel), [_fit(plane), _fit(barrel)]
    for k, single in enumerate(alone):
        assert np.allclose(together.normal[k], single.normal[0], atol=1e-9)
        assert np.isclose(together.curvature[k], single.curvature[0], rtol=1e-6)


def test_group_starts_are_the_offsets_of_each_group() -> None:
    assert group_starts(np.array([3, 1, 4])).tolist() == [0, 3, 4]

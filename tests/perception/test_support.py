"""H, the height over the support: which steps across a border are evidence of a region's thickness."""

from __future__ import annotations

import numpy as np

from heapseg.perception.borders import Steps
from heapseg.perception.fits import Fits
from heapseg.perception.params import LookParams
from heapseg.perception.support import support_heights


def _pair_support(
    step: float,
    normal_low: tuple[float, float, float] = (0.0, 0.0, 1.0),
    curvature_low: float = 0.0,
    lower: int = 1,
) -> dict[int, float]:
    """H support of region 2 stepping `step` down onto region `lower` (1, or 9: the tray), both level."""
    fits = Fits(
        centroid=np.array([[0.0, 0.0, 0.05], [0.08, 0.0, 0.05 + step]]),
        normal=np.array([normal_low, [0.0, 0.0, 1.0]]),
        curvature=np.array([curvature_low, 0.0]),
    )
    steps = Steps(
        upper=np.array([2]),
        lower=np.array([lower]),
        border=np.array([20]),
        fraction=np.array([1.0]),
        median_step=np.array([step]),
        mean_step=np.array([step]),
        thin=np.array([20]),
        thin_median=np.array([step]),
        upper_z=np.array([0.05 + step]),
    )
    return support_heights(np.array([1, 2]), fits, steps, LookParams())


def test_a_step_thinner_than_any_plate_is_no_support() -> None:
    """Two fragments of one box top a millimetre apart: neither is a plate lying on the other."""
    assert _pair_support(0.0011) == {}
    assert _pair_support(0.003) == {2: 0.003}


def test_a_thin_step_onto_a_steep_or_curved_surface_is_no_plate_thickness() -> None:
    """Something leaning on the region's wall (a box's side face, a tube's barrel) is not under it."""
    steep = (float(np.sin(np.radians(40))), 0.0, float(np.cos(np.radians(40))))
    assert _pair_support(0.004, normal_low=steep) == {}
    assert _pair_support(0.004, curvature_low=30.0) == {}
    assert _pair_support(0.02, normal_low=steep) == {2: 0.02}  # a tall step is the region's own height


def test_a_thin_step_down_to_the_tray_always_counts() -> None:
    assert _pair_support(0.004, lower=9) == {2: 0.004}
    assert _pair_support(0.001, lower=9) == {2: 0.001}

"""The shape rules: a numbered table tried in order, each rule reachable, and the thresholds it holds."""

from __future__ import annotations

import numpy as np
import pytest

from heapseg.perception.params import LookParams
from heapseg.perception.shape_rules import SHAPE_RULES, Evidence, classify, end_caps, shape_rule
from heapseg.vocabulary import Shape

P = LookParams()


def shape(
    curvature: float,
    width: float,
    height: float,
    length: float = 0.0,
    in_heap: bool = False,
    low: float = np.inf,
    cos_tilt: float = 1.0,
) -> Shape:
    """A region that is a whole surface by itself (no fragments elsewhere)."""
    return classify(Evidence(curvature, width, length, width, height, low, in_heap, cos_tilt), P)


def test_the_rules_are_numbered_in_order_with_a_reason_each_and_a_last_that_always_holds() -> None:
    assert [r.number for r in SHAPE_RULES] == list(range(1, len(SHAPE_RULES) + 1))
    assert all(r.why and "\n" not in r.why for r in SHAPE_RULES)
    assert SHAPE_RULES[-1].holds(Evidence(0.0, 0.0), P)
    assert {r.shape for r in SHAPE_RULES} == set(Shape)


EXAMPLES = {  # rule number -> evidence it decides (each would pass the rules after it too, except 6)
    1: Evidence(50.0, 0.03, surface_height=0.004),
    2: Evidence(0.0, 0.03, surface_height=0.004, end_cap=True),
    3: Evidence(0.0, 0.1, 0.1, 0.1, surface_height=0.004, in_heap=True, surface_low=0.0),
    4: Evidence(0.0, 0.13, 0.2, 0.13, surface_height=0.05, in_heap=True, surface_low=0.0),
    5: Evidence(0.0, 0.04, 0.05, 0.04, surface_height=0.03, in_heap=True, surface_low=0.02),
    6: Evidence(0.0, 0.04, 0.05, 0.04, surface_height=0.03, in_heap=True, surface_low=0.03),
}


@pytest.mark.parametrize("number", sorted(EXAMPLES))
def test_every_rule_decides_some_region_before_the_ones_after_it(number: int) -> None:
    assert shape_rule(EXAMPLES[number], P).number == number


def test_classify_thresholds() -> None:
    assert shape(50.0, 0.03, 0.03) is Shape.TUBE
    assert shape(50.0, 0.01, 0.03) is Shape.BOX  # too narrow for curvature to mean anything
    assert shape(0.0, 0.1, 0.004) is Shape.FLAT
    assert shape(0.0, 0.1, 0.04) is Shape.BOX


def test_classify_curvature_threshold_grows_as_the_region_narrows() -> None:
    assert shape(32.0, 0.014, 0.03) is Shape.TUBE  # needs 10 * (24 / 14)^2 = 29 1/m
    assert shape(27.0, 0.014, 0.03) is Shape.BOX
    assert shape(100.0, 0.011, 0.03) is Shape.BOX  # under six pixels: never a tube


def test_classify_a_curved_fit_wider_than_its_barrel_is_no_tube() -> None:
    """C = 31 /m is a 6.5 cm barrel: a 12 cm wide region with that curvature is a bent fit, not a tube."""
    assert shape(31.0, 0.05, 0.03) is Shape.TUBE
    assert shape(31.0, 0.12, 0.04) is Shape.BOX
    assert shape(19.0, 0.05, 0.04) is Shape.BOX  # under 20 /m: a radius over 5 cm


def test_classify_a_surface_larger_than_any_parcel_face_is_flat_only_in_a_heap() -> None:
    assert shape(0.0, 0.13, 0.05, 0.2, in_heap=True) is Shape.FLAT
    assert shape(0.0, 0.13, 0.05, 0.2, in_heap=False) is Shape.BOX  # the paper's flat over a box
    assert shape(0.0, 0.1, 0.05, 0.14, in_heap=True) is Shape.BOX


def test_classify_a_surface_lower_than_any_parcel_is_flat_only_in_a_heap() -> None:
    """A plate fragment deep in the heap steps 3 cm down past its raised edge, but stands only 2 cm high."""
    assert shape(0.0, 0.04, 0.03, 0.05, in_heap=True, low=0.02) is Shape.FLAT
    assert shape(0.0, 0.04, 0.03, 0.05, in_heap=False, low=0.02) is Shape.BOX  # alone: as seen
    assert shape(0.0, 0.04, 0.03, 0.05, in_heap=True, low=0.027) is Shape.BOX
    assert shape(60.0, 0.03, 0.03, 0.05, in_heap=True, low=0.02) is Shape.TUBE


def test_classify_a_tilted_box_face_may_stand_lower_by_the_cosine_of_its_tilt() -> None:
    """A box resting on an edge shows a 50 degree face whose low edge is 3 cm x cos 50 = 1.9 cm up."""
    cos50 = float(np.cos(np.radians(50.0)))
    assert shape(0.0, 0.04, 0.03, 0.05, in_heap=True, low=0.018, cos_tilt=cos50) is Shape.BOX
    assert shape(0.0, 0.04, 0.03, 0.05, in_heap=True, low=0.012, cos_tilt=cos50) is Shape.FLAT


def test_a_fragment_takes_the_flat_rules_from_its_whole_surface_but_rule_1_from_itself() -> None:
    """Half of a plate cut by a box across it: 8 cm long alone, 20 cm as the plate; the plate's curvature
    (none) is its own, so a curved fragment stays a tube whatever the surface."""
    half = Evidence(0.0, 0.08, 0.20, 0.10, surface_height=0.05, surface_low=0.05, in_heap=True)
    assert classify(half, P) is Shape.FLAT
    assert classify(half._replace(surface_length=0.08, surface_width=0.08), P) is Shape.BOX
    assert classify(half._replace(curvature=40.0, width=0.04), P) is Shape.TUBE


def _flush(*pairs: tuple[int, int]) -> tuple[np.ndarray, np.ndarray]:
    a, b = np.array(pairs, dtype=np.int64).T
    return a, b


def test_an_end_face_is_a_short_planar_region_flush_with_a_long_barrel() -> None:
    """Region 1 a barrel 20 x 5 cm (C = 40 /m, diameter 5 cm), region 2 a 4 cm disc, region 3 a 12 cm box."""
    ids, barrels = [1, 2, 3], [True, False, False]
    length, width, curvature = [0.20, 0.04, 0.12], [0.05, 0.04, 0.08], np.array([40.0, 0.0, 0.0])
    assert end_caps(ids, barrels, length, width, curvature, _flush((2, 1), (1, 3)), P) == {1}
    stubby = [0.06, 0.04, 0.12]  # a "barrel" barely longer than wide: a box face that fits as curved
    assert end_caps(ids, barrels, stubby, width, curvature, _flush((2, 1)), P) == set()
    assert end_caps(ids, [False, False, False], length, width, curvature, _flush((2, 1)), P) == set()

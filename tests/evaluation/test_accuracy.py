"""Totals of Look scores: rates from sums, and state disagreements that say what vision missed."""

from __future__ import annotations

from heapseg.evaluation.accuracy import LookScore, Totals


def _score(agrees: bool, unmatched: tuple[str, ...] = (), shape_errors: tuple[str, ...] = ()) -> LookScore:
    return LookScore(
        regions=10,
        purity_sum=9.5,
        visible_objects=8,
        over_segmented=1,
        under_segmented=0,
        shape_checked=10,
        shape_right=9,
        edges_found=6,
        edges_found_right=5,
        visible_true_edges=8,
        visible_true_edges_found=5,
        state_agrees=agrees,
        hidden=(),
        shape_errors=shape_errors,
        unmatched=unmatched,
    )


def test_rates_are_micro_averages_of_the_sums() -> None:
    t = Totals()
    t.add(_score(True), "seed 0", "OVERLAPPED", "OVERLAPPED")
    t.add(_score(False), "seed 1", "OVERLAPPED", "UNSTABLE")
    r = t.rates()
    assert r["shape_class_accuracy"] == 18 / 20
    assert r["edge_precision"] == 10 / 12 and r["edge_recall_visible"] == 10 / 16
    assert r["state_agreement"] == 0.5


def test_a_disagreement_names_the_unseen_objects_and_the_tube_errors() -> None:
    t = Totals()
    t.add(
        _score(
            False,
            ("tube-4 (41 px seen)",),
            ("region 3 (flat-1): box for flat", "region 5 (flat-2): tube for flat"),
        ),
        "seed 311",
        "OVERLAPPED",
        "UNSTABLE",
    )
    t.add(_score(False), "seed 312", "AMBIGUOUS", "OVERLAPPED")
    assert t.disagreements == [
        "seed 311: vision OVERLAPPED, truth UNSTABLE (no region for tube-4 (41 px seen); "
        "region 5 (flat-2): tube for flat)",
        "seed 312: vision AMBIGUOUS, truth OVERLAPPED",
    ]

"""The trail of an episode: what each action did, against the truth; and one shake of a heap."""

from __future__ import annotations

from heapseg.experiments import plan
from heapseg.experiments.trail import episode_trail, shake_trial
from heapseg.vocabulary import ActionKind, MailClass, SceneState

from .conftest import ROOT


def test_a_ring_of_flexible_flats_is_shaken_then_picked_apart() -> None:
    (job,) = plan(
        [str(ROOT / "strategies/strategy-1.yaml")], [str(ROOT / "scenes/families/ring-3.yaml")], (0,), 4
    )
    r = episode_trail(job)
    assert r["looks"][0] == [SceneState.AMBIGUOUS, SceneState.AMBIGUOUS]  # perceived, true
    kinds = [a["kind"] for a in r["acts"]]
    assert kinds[:2] == [ActionKind.SHAKE, ActionKind.SHAKE]  # rule 5: displace globally first
    shake = r["acts"][0]
    assert (
        shake["rings_before"] == 1
        and shake["flat_ring_before"]
        and shake["look_before"] == SceneState.AMBIGUOUS
    )
    pick = next(a for a in r["acts"] if a["kind"] == ActionKind.PICK)
    assert pick["target"]["kind"] == MailClass.FLAT and pick["target"]["flexible"] and pick["target_in_ring"]
    assert pick["loss"] is (pick["pathological"] is not None and "lost" in pick["pathological"])


def test_a_shake_at_the_stage_limits_leaves_the_ring_whole() -> None:
    (job,) = plan(
        [str(ROOT / "strategies/strategy-1.yaml")], [str(ROOT / "scenes/families/ring-3.yaml")], (0,)
    )
    t = shake_trial(job, 2.5)
    assert t["event"] == "shaken" and t["rings_before"] == 1 and t["rings_broken"] == 0
    assert t["truth_before"] == t["truth_after"] == SceneState.AMBIGUOUS

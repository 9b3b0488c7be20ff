"""The pieces of what the page is told while an action runs: the sensor sampler, the intent and its 3D
drawing, and the decisive primitive of a failed action (issue 14)."""

from __future__ import annotations

import warnings
from typing import Any

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from heapseg.actions.automaton import ActionAutomaton, FinalState
from heapseg.actions.outcome import ActionOutcome, PrimitiveRecord
from heapseg.control.model import ActionRequest
from heapseg.control.planners.drawing import shapes_of
from heapseg.perception.image import CameraModel
from heapseg.server import failures, intent, sampling
from heapseg.server import messages as M
from heapseg.server.intent3d import IntentDrawing, segments
from heapseg.vocabulary import Tool

CAMERA = CameraModel.overhead(320, 240, 45.0, 0.8)


def test_the_sampler_samples_by_simulation_time_and_sends_what_is_new() -> None:
    sent: list[M.SensorSamples] = []
    value = {"v": 0.0}
    s = sampling.SensorSampler(lambda: {"vacuum": value["v"]}, lambda: [], sent.append, period=0.01)
    s.begin(3, sim_time=10.0)
    for i in range(100):  # 2 ms physics steps over 0.2 s
        value["v"] = float(i)
        s.offer(10.0 + i * 0.002)
    trace = s.end()
    assert trace is not None
    assert (
        len(trace.times) == 20 and trace.times[0] == 0.0 and trace.times[-1] == pytest.approx(0.19, abs=0.003)
    )
    assert trace.readings["vacuum"] == [float(i) for i in range(0, 100, 5)]
    # Batches cover the trace once, in order, each starting where the last ended.
    firsts = [b.first for b in sent]
    assert firsts[0] == 0 and sum(len(b.times) for b in sent) == 20
    assert firsts == sorted(firsts) and all(b.step == 3 for b in sent)
    s.offer(11.0)
    assert len(s.times) == 20, "no samples after the step ended"


def test_a_long_trace_is_thinned_keeping_its_ends() -> None:
    s = sampling.SensorSampler(lambda: {"w": 1.0}, lambda: [], lambda _: None, period=0.001)
    s.begin(1, 0.0)
    n = sampling.MAX_SAMPLES * 3 + 7
    for i in range(n):
        s.offer(i * 0.001)
    trace = s.end()
    assert trace is not None
    assert len(trace.times) <= sampling.MAX_SAMPLES
    assert trace.times[0] == 0.0 and trace.times[-1] == pytest.approx((n - 1) * 0.001)


@given(
    x=st.floats(-0.15, 0.15),
    y=st.floats(-0.1, 0.1),
    angle=st.floats(0, 2 * np.pi),
    reach=st.floats(0.01, 0.1),
)
def test_a_push_intent_projects_its_point_and_path_into_the_image(
    x: float, y: float, angle: float, reach: float
) -> None:
    direction = (float(np.cos(angle)), float(np.sin(angle)))
    req = ActionRequest("push", point=(x, y, 0.02), direction=direction, distance=reach, target_region=4)
    i = intent.intent(7, req, "push_tool", CAMERA)
    point, path = i.shapes
    assert (point.kind, path.kind, i.target_region, i.tool) == ("point", "path", 4, "push_tool")
    start, end = np.array(path.points)
    assert np.linalg.norm(end[:2] - start[:2]) == pytest.approx(reach)
    (u0, v0), (u1, v1) = path.pixels
    # The overhead camera's image x is tray +x and image y is tray -y: the arrow points the same way.
    if reach * abs(direction[0]) > 0.005:
        assert np.sign(u1 - u0) == np.sign(direction[0])
    if reach * abs(direction[1]) > 0.005:
        assert np.sign(v1 - v0) == -np.sign(direction[1])


def test_an_idle_intent_clears_and_a_look_has_no_shapes() -> None:
    assert intent.idle(3).action == ""
    look = intent.intent(1, ActionRequest("look"), "gripper", CAMERA)
    assert look.shapes == [] and look.target_point is None


class FakeScene:
    """viser's scene as far as drawing goes: removing a node removes its children, and removing one
    already removed warns (the soak's log had a warning for each label of each intent)."""

    def __init__(self) -> None:
        self.nodes: dict[str, Any] = {}

    def _add(self, name: str, **kw: Any) -> Any:
        scene = self

        class Handle:
            def remove(self) -> None:
                if name not in scene.nodes:
                    warnings.warn(f"Attempted to remove already removed node: {name}", stacklevel=2)
                for node in [n for n in scene.nodes if n == name or n.startswith(name + "/")]:
                    scene.nodes.pop(node)

        self.nodes[name] = kw
        return Handle()

    def add_point_cloud(self, name: str, points: Any, colors: Any, **kw: Any) -> Any:
        return self._add(name, points=points)

    def add_line_segments(self, name: str, points: Any, colors: Any, **kw: Any) -> Any:
        return self._add(name, segments=points)

    def add_label(self, name: str, text: str, **kw: Any) -> Any:
        return self._add(name, text=text)


class FakeServer:
    def __init__(self) -> None:
        self.scene = FakeScene()


def test_the_3d_view_draws_each_shape_with_its_label_and_clears_when_idle() -> None:
    server = FakeServer()
    drawing = IntentDrawing(server)
    footprint = intent.shape("polygon", "finger L", [[0, 0, 0], [0.01, 0, 0], [0.01, 0.02, 0]], None)
    req = ActionRequest("push", point=(0.0, 0.0, 0.01), direction=(1.0, 0.0), distance=0.05)
    drawing.show(intent.intent(2, req, "push_tool", CAMERA, [footprint]))
    labels = sorted(n["text"] for n in server.scene.nodes.values() if "text" in n)
    assert labels == ["contact point", "finger L", "push path 5 cm", "push with push_tool"]
    poly = next(n for n in server.scene.nodes.values() if "segments" in n and len(n["segments"]) == 3)
    assert np.allclose(poly["segments"][-1][1][:2], [0, 0]), "a polygon is closed"
    drawing.show(intent.idle(3))
    assert server.scene.nodes == {} and drawing.shown == []


def test_segments_of_a_path_join_consecutive_points() -> None:
    s = intent.shape("path", "p", [[0, 0, 0], [1, 0, 0], [1, 1, 0]], None)
    assert segments(s).shape == (2, 2, 3)


TOY = ActionAutomaton(
    "toy",
    "A",
    {"A": "approach", "B": "grasp", "R": "retreat"},
    (("A", "ok", "B"), ("B", "held", "DONE"), ("B", "empty", "R"), ("R", "*", "FAILED")),
    {"DONE": FinalState("picked"), "FAILED": FinalState("no_contact", "unable_to_pick")},
)


def test_the_decisive_primitive_is_the_one_after_which_success_was_out_of_reach(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    records = (
        PrimitiveRecord("approach", "A", 1.0, "ok", {"wrist_force": 2.0}),
        PrimitiveRecord("grasp", "B", 2.0, "empty", {"jaw_force_left": 0.3}),
        PrimitiveRecord("retreat", "R", 3.0, "lifted", {"wrist_force": 1.0}),
    )
    out = ActionOutcome("pick", "no_contact", "unable_to_pick", {}, {}, records, 3.0, "gripper", "FAILED")
    assert failures.can_succeed(TOY) == {"A", "B", "DONE"}
    monkeypatch.setattr(failures, "_automata", lambda: (TOY,))
    assert failures.decisive(out) is records[1], "not the retreat that came after it"
    text = failures.explain(out)
    assert "primitive grasp in state B gave 'empty'" in text and "jaw_force_left 0.3 N" in text
    assert failures.explain(None) == ""
    ok = ActionOutcome("pick", "picked", None, {}, {}, records[:1], 1.0, "gripper", "DONE")
    assert failures.explain(ok) == ""


def test_a_planned_pick_shows_its_plan_and_one_rejected_candidate_of_each_reason() -> None:
    """Issue 11 item 6: the chosen grasp's finger footprints and the rejected candidates (faint, labelled
    with their reason) reach the range image and the 3D view before the action runs."""
    from tests.control.test_requests import pick_request, row_of_three

    req, _ = pick_request("strategy-1", Tool.GRIPPER, row_of_three())
    assert req.plan is not None
    now = intent.intent(2, req, Tool.GRIPPER, CAMERA)
    planned = now.shapes[1:]  # after the target point
    assert [(s.kind, s.label, s.chosen) for s in planned] == [
        (p.kind, p.label, p.chosen) for p in shapes_of(req.plan)
    ]
    assert any(s.chosen for s in planned) and any(not s.chosen for s in planned)
    assert all(s.label.startswith("rejected") for s in planned if not s.chosen)
    assert all(len(s.pixels) == len(s.points) > 0 for s in planned)
    server = FakeServer()
    drawing = IntentDrawing(server)
    drawing.show(now)
    assert set(drawing.shown) >= {s.label for s in planned}

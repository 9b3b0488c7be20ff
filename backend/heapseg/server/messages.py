"""Every websocket message, defined once. `heapseg.server.tsgen` writes the TypeScript side from these.

Text frames carry JSON objects; frames marked binary carry one msgpack map (numpy arrays as raw bytes),
zlib-compressed (RFC 1950).
Each message has a literal `type`. Messages that supersede each other (frames, range images, selection)
are coalesced per client: a slow client gets the newest, not a backlog.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from typing import Any, Literal

from heapseg.control.diagram import Diagram, DiagramEdge, DiagramState

PROTOCOL_VERSION = 5
"""Bumped whenever a message changes; the client sends its version in `client_hello`."""


@dataclass(frozen=True)
class RegionView:
    id: int
    shape: str
    topmost: bool
    pixels: int
    centroid: list[float]
    image_centroid: list[float]
    object_id: int
    """The simulated object most of the region's pixels show (0: none); for linked selection only."""


@dataclass(frozen=True)
class AlternativeView:
    transition: int
    label: str
    enabled: bool
    reason: str
    weighed: bool
    """False: a transition of higher priority fired before this one was resolved (enabled or not unknown)."""


@dataclass(frozen=True)
class ObjectView:
    id: int
    name: str
    kind: str
    in_tray: bool
    where: Literal["tray", "bin", "held", "lost"] = "tray"
    """Simulation truth (the robot never reads it): in the tray, in the release bin, still held by the
    robot, or lost (anywhere else: on the floor, thrown by a shake)."""


@dataclass(frozen=True)
class Threshold:
    """A line on a sensor's chart: a limit the actions compare that reading with."""

    sensor: str
    value: float
    label: str


@dataclass(frozen=True)
class SensorTraceView:
    """Sensor readings sampled through a step's action (simulation time), not one reading per step."""

    times: list[float]
    """Seconds of simulation time since the action began."""
    readings: dict[str, list[float]]
    """One list per sensor, aligned with `times`."""
    thresholds: list[Threshold]


@dataclass(frozen=True)
class IntentShape:
    """A shape of what the robot means to do: a point, points, a polygon or a path (finger footprints, a
    seal point, a push path), in the tray frame and in the range image's pixels."""

    kind: Literal["point", "points", "polygon", "path"]
    label: str
    points: list[list[float]]
    """Tray frame (origin at the centre of the tray surface, z up), metres."""
    pixels: list[list[float]]
    """The same points projected into the range image, (u, v)."""
    chosen: bool = True
    """Part of what the robot will do; False: a planner's rejected candidate (its reason in `label`), drawn
    faintly."""


@dataclass(frozen=True)
class HeldView:
    """An action held mid-way by "step one primitive": the primitive that just ran and what it read."""

    action: str
    state: str
    """The action automaton's state the primitive ran in."""
    primitive: str
    result: str
    sim_time: float
    readings: dict[str, float]
    transition: int = -1
    """The transition whose action is held (-1: the user's manual action): the step being made, not the
    frame's `fired_transition`, which fired the step before."""
    fired_from: str = ""
    """The automaton state `transition` fired from."""


@dataclass(frozen=True)
class Intent:
    """Server -> client: what the robot is doing now (sent as an action begins; `action` "" when it is
    idle), to draw in the 3D view and on the range image. Other planners add their own `shapes`."""

    step: int
    """The step the action will make."""
    action: str
    tool: str
    target_region: int
    """The region of the last Look the action acts on (0: none)."""
    target_point: list[float] | None
    """Where the tool is applied, tray frame."""
    direction: list[float] | None
    """A push's direction, a unit vector in the tray's xy plane."""
    notes: list[str]
    """The rules that shaped the request."""
    shapes: list[IntentShape]
    type: Literal["intent"] = "intent"


@dataclass(frozen=True)
class SensorSamples:
    """Server -> client: readings sampled while an action runs, `first` the index of the first sample in
    the action's trace (the step's frame then carries the whole trace)."""

    step: int
    first: int
    times: list[float]
    readings: dict[str, list[float]]
    thresholds: list[Threshold]
    type: Literal["sensor_samples"] = "sensor_samples"


@dataclass(frozen=True)
class Hello:
    """Server -> client on connect."""

    client_id: str
    protocol: int
    version: str
    controller: str | None
    token_required: bool
    viser_path: str
    type: Literal["hello"] = "hello"


@dataclass(frozen=True)
class Frame:
    """Server -> client: the session at one step (the latest, or the one the timeline shows)."""

    step: int
    history: int
    """Number of recorded steps (the timeline's length)."""
    running: bool
    done: bool
    end_reason: str
    scene: str
    seed: int
    strategy: str
    strategy_path: str
    automaton_state: str
    scene_state: str
    fired_transition: int
    """Index of the transition just fired (-1: none)."""
    state_before: str
    guard_values: dict[str, str]
    why: str
    alternatives: list[AlternativeView]
    request: dict[str, Any]
    pathological: str | None
    regions: list[RegionView]
    edges: list[list[int]]
    cycles: list[list[int]]
    objects: list[ObjectView]
    sensors: dict[str, float]
    sim_time: float
    speed: float
    server_time: float
    """time.time() on the server when the frame was made (for latency measurements)."""
    fired_at: float
    """time.time() on the server when the transition of this step fired (0: step 0). The page measures the
    delay from here to painting the highlight, with a clock offset it measures by `ping`/`pong`."""
    breakpoints: dict[str, list[str]]
    held: HeldView | None = None
    """Set while an action is held after a primitive (the step and its Look are the point before it)."""
    overlays: dict[str, bool] = dataclasses.field(default_factory=dict)
    """The 3D view's overlays (contacts, forces) as every tab sees them."""
    truth_note: str = ""
    """Simulation truth the robot does not know (objects lost: fallen out of the tray), apart from what its
    sensors reported; "" when truth has nothing to add."""
    sensor_trace: SensorTraceView | None = None
    """The readings sampled through this step's action (None: step 0, or a step without one)."""
    intent: Intent | None = None
    """What this step's action meant to do (None: step 0, or a look or stop)."""
    type: Literal["frame"] = "frame"


@dataclass(frozen=True)
class DiagramMsg:
    """Server -> client: the automaton (states with kinds, transitions) of the session's strategy."""

    diagram: Diagram
    text: str = ""
    """The running strategy's text: what a page's editor opens (not the file on disk, which may differ)."""
    path: str = ""
    """The file it was loaded as (the editor's Apply names it strategies/NAME.yaml, saved or not)."""
    saved: bool = False
    """Whether `text` is that file as it is on disk (False: an edit applied, not saved)."""
    pending: str = ""
    """The name of a strategy applied but not running yet: it takes over at the next Look ('' none)."""
    pending_text: str = ""
    type: Literal["diagram"] = "diagram"


@dataclass(frozen=True)
class LogEntry:
    """Server -> client: one event of the run; `step` links it to the timeline."""

    step: int
    kind: Literal["transition", "pathological", "manual", "breakpoint", "info", "fork", "lost"]
    text: str
    state_before: str
    state_after: str
    detail: str = ""
    """Why, in the action's own terms: the primitive that failed and what its sensors read."""
    type: Literal["log"] = "log"


@dataclass(frozen=True)
class LogReset:
    """Server -> client: forget the log (a reset or a fork); `entries` is the log to keep."""

    entries: list[LogEntry]
    type: Literal["log_reset"] = "log_reset"


@dataclass(frozen=True)
class Lease:
    """Server -> clients: who controls the session (None: nobody)."""

    controller: str | None
    type: Literal["lease"] = "lease"


@dataclass(frozen=True)
class Selection:
    """Both ways: the selected object (and the region showing it), shared by every panel."""

    object_id: int
    """0: nothing selected."""
    region_id: int
    source: str
    type: Literal["selection"] = "selection"


@dataclass(frozen=True)
class ErrorMsg:
    """Server -> client: a malformed message or a refused request; nothing was changed."""

    message: str
    type: Literal["error"] = "error"


@dataclass(frozen=True)
class RangeImageMsg:
    """Server -> client, binary (zlib-compressed msgpack): the range image, depth in 0.1 mm (uint16, 0 = no
    return) and the region label image (uint16), row-major, little-endian. `live` images come mid-action and
    carry the labels of the last Look."""

    step: int
    width: int
    height: int
    depth: bytes
    labels: bytes
    live: bool
    server_time: float
    type: Literal["range_image"] = "range_image"


@dataclass(frozen=True)
class ClientHello:
    """Client -> server, first message."""

    protocol: int
    type: Literal["client_hello"] = "client_hello"


@dataclass(frozen=True)
class Ping:
    """Client -> server: answered by a `pong` with the same `t`."""

    t: float
    type: Literal["ping"] = "ping"


@dataclass(frozen=True)
class Pong:
    """Server -> client: `t` echoed, and the server's clock when it answered (the page's clock offset)."""

    t: float
    server_time: float
    type: Literal["pong"] = "pong"


@dataclass(frozen=True)
class Ack:
    """Client -> server: the page has handled and painted `received` messages (flow control: the server keeps
    only a few unacknowledged messages in flight, so a slow page gets the newest state, not a backlog)."""

    received: int
    type: Literal["ack"] = "ack"


SERVER_MESSAGES: tuple[type, ...] = (
    Hello,
    Frame,
    DiagramMsg,
    LogEntry,
    LogReset,
    Lease,
    Selection,
    ErrorMsg,
    RangeImageMsg,
    Pong,
    Intent,
    SensorSamples,
)
CLIENT_MESSAGES: tuple[type, ...] = (ClientHello, Selection, Ping, Ack)
PARTS: tuple[type, ...] = (
    DiagramState,
    DiagramEdge,
    Diagram,
    RegionView,
    AlternativeView,
    ObjectView,
    HeldView,
    Threshold,
    SensorTraceView,
    IntentShape,
)
BINARY: tuple[type, ...] = (RangeImageMsg,)


def message_type(cls: Any) -> str:
    """The literal `type` of a message class."""
    return str(cls.__dataclass_fields__["type"].default)


def to_dict(msg: Any) -> dict[str, Any]:
    return dataclasses.asdict(msg)


class MessageError(ValueError):
    """A client message that is not one of `CLIENT_MESSAGES`, or has wrong fields."""


def parse_client(data: Any) -> Any:
    """A client message from decoded JSON, checked field by field (no coercion)."""
    if not isinstance(data, dict) or not isinstance(data.get("type"), str):
        raise MessageError("a message is a JSON object with a string 'type'")
    by_type = {message_type(c): c for c in CLIENT_MESSAGES}
    cls = by_type.get(data["type"])
    if cls is None:
        raise MessageError(f"unknown message type {data['type']!r}")
    kwargs: dict[str, Any] = {}
    for f in dataclasses.fields(cls):
        if f.name == "type":
            continue
        if f.name not in data:
            raise MessageError(f"{data['type']}: missing field {f.name!r}")
        value = data[f.name]
        want: Any = {"int": int, "float": (int, float), "str": str}.get(str(f.type))
        if want is not None and (not isinstance(value, want) or isinstance(value, bool)):
            raise MessageError(f"{data['type']}.{f.name}: expected {f.type}")
        kwargs[f.name] = value
    extra = set(data) - {f.name for f in dataclasses.fields(cls)}
    if extra:
        raise MessageError(f"{data['type']}: unknown fields {sorted(extra)}")
    return cls(**kwargs)

"""Scene values: frozen, validated, independent of the file they came from.

The limits a scene file must keep are defined here once; the published schema (`heapseg.scene.schema`) and
the loader's checks both read them.
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace
from typing import Final, Literal

from heapseg.errors import HeapsegError
from heapseg.vocabulary import MailClass

MESH: Final = "mesh"
"""The kind of a user's object read from a mesh file; its mail class is declared beside it."""
Kind = MailClass | Literal["mesh"]
"""What a scene object is: a piece of mail of one class, or a mesh standing for one."""
KINDS: tuple[Kind, ...] = (*MailClass, MESH)
CLASSES: tuple[MailClass, ...] = tuple(MailClass)

MAX_MASS = 0.45
"""Every object weighs under one pound, as in the paper's experiments."""
MIN_MASS = 0.005
"""kg, about a letter: a lighter body under a heavier one makes MuJoCo's contact solver stiff and unstable."""
MIN_SIDE = 0.002
"""No side is thinner than the thinnest flat, 2 mm: a thinner body falls between the sensor's pixels, and its
inertia sinks toward MuJoCo's floor (a 1e-9 m box does not compile)."""
FLAT_THICKNESS = (0.002, 0.006)
"""Flats are thin plates, 2 to 6 mm."""
DEFAULT_TRAY = (0.60, 0.45)
TRAY_SIDE = (0.1, 2.0)
"""A tray side is longer than 0.1 m and at most 2 m."""
MAX_HEIGHT = 1.0
"""No object is placed higher than this above the tray (the range sensor looks down from 1.2 m)."""
MAX_ANGLE_DEG = 360.0
"""Angles (rpy, yaw) are degrees within one turn either way."""
MAX_SCALE = 1000.0
"""A mesh's scale factor: 0.001 reads a file in millimetres, 1 one in metres; more is surely a mistake."""
MIN_SCALE = 1e-4
"""A mesh's smallest scale factor (a file in tenths of a millimetre); the scaled object keeps `MIN_SIDE`."""
MAX_OBJECTS = 40
"""Objects in a cell, explicit and random together. More do not fit the tray in a few layers: 40 settled in
13 s simulated (10 s of CPU), while 60 kept escaping the tray and took 110 s simulated (170 s of CPU)."""
MAX_COUNT = MAX_OBJECTS
"""Objects in a random heap."""
MAX_LAYERS = 12
"""Layers a stacked heap may ask for: more than a dozen thin flats and boxes topple before they are built."""
MAX_SEED = 2**31 - 1
MAX_MESH_BYTES = 8 << 20
"""A mesh file's size: an ASCII STL of `MAX_MESH_FACES` triangles takes about 5 MiB."""
MAX_MESH_FACES = 20_000
"""Triangles in a mesh file: enough for any parcel-sized object; each one costs the convex decomposition."""
MAX_PATH_LENGTH = 1024
"""Characters of a mesh file's path as a scene file writes it."""
MIN_SPREAD = 0.1
"""A random heap is poured over at least a tenth of the tray per axis (less piles it into a tower)."""


class SeedError(HeapsegError):
    """A seed outside 0 to `MAX_SEED`."""


def check_seed(seed: int | None, what: str = "seed") -> int | None:
    """`seed` if it is None or a whole number 0 to `MAX_SEED`, what numpy's generators and the schema take."""
    if seed is not None and (
        isinstance(seed, bool) or not isinstance(seed, int) or not 0 <= seed <= MAX_SEED
    ):
        raise SeedError(f"{what} must be a whole number 0 to {MAX_SEED}, got {seed!r}")
    return seed


@dataclass(frozen=True)
class MeshRef:
    """A user's object from a mesh file (OBJ or STL), scaled, and the mail class it stands for."""

    path: str
    """Absolute path of the mesh file."""
    scale: tuple[float, float, float]
    cls: MailClass
    """parcel, flat or tube: what the truth says the Look should see it as."""


@dataclass(frozen=True)
class ObjectSpec:
    """One object of the mail stream, as a scene file declares it."""

    kind: Kind
    size: tuple[float, ...]
    """parcel/flat: (x length, y width, z height); tube: (length, diameter), axis along local x."""
    position: tuple[float, ...]
    """(x, y, z) centre in the tray frame, or (x, y): drop it from above onto whatever is below."""
    rpy_deg: tuple[float, float, float] = (0.0, 0.0, 0.0)
    mass: float | None = None
    porous: bool = False
    hole: bool = False
    cavity: bool = False
    flexible: bool = False
    name: str | None = None
    mesh: MeshRef | None = None
    """Set for kind mesh; then `size` is the scaled mesh's bounding box (x, y, z)."""
    line: int | None = field(default=None, compare=False)
    """The line of the scene file that declares it, for messages about it (a compile error, instability)."""

    def __post_init__(self) -> None:
        # Code may build specs from plain strings ("parcel"); the value holds the vocabulary's member.
        if self.kind != MESH:
            object.__setattr__(self, "kind", MailClass(self.kind))

    @property
    def mail_class(self) -> MailClass:
        """The kind of mail this object is: a mesh stands for the class its file declares."""
        if self.mesh is not None:
            return self.mesh.cls
        assert isinstance(self.kind, MailClass), f"a {self.kind} object without its mesh"
        return self.kind

    @property
    def dropped(self) -> bool:
        return len(self.position) == 2

    @property
    def half_extents(self) -> tuple[float, float, float]:
        """Half sizes along the object's local axes."""
        if self.kind == MailClass.TUBE:
            length, diameter = self.size
            return (length / 2, diameter / 2, diameter / 2)
        return (self.size[0] / 2, self.size[1] / 2, self.size[2] / 2)


@dataclass(frozen=True)
class RandomSpec:
    """A random heap: `count` objects of a kind mix, poured in waves and left to settle."""

    count: int
    mix: tuple[tuple[MailClass, float], ...] = (
        (MailClass.PARCEL, 0.4),
        (MailClass.FLAT, 0.4),
        (MailClass.TUBE, 0.2),
    )
    porous: float = 0.0
    hole: float = 0.0
    cavity: float = 0.0
    seed: int = 0
    spread: float = 0.45
    """Fraction of the tray (per axis) over which objects are poured: smaller piles higher."""
    flexible: bool = False
    """Every flat of the heap is flexible (bends under its weight and under contact)."""
    layers: int | None = None
    """Stack the heap to this many object layers (the support graph's longest chain) instead of pouring."""
    line: int | None = field(default=None, compare=False)
    """The line of the scene file's random block."""

    def __post_init__(self) -> None:
        object.__setattr__(self, "mix", tuple((MailClass(c), w) for c, w in self.mix))


@dataclass(frozen=True)
class SceneSpec:
    """A scene: the tray, explicit objects and an optional random block."""

    name: str
    description: str = ""
    tray_size: tuple[float, float] = DEFAULT_TRAY
    settle: bool = True
    objects: tuple[ObjectSpec, ...] = ()
    random: RandomSpec | None = None
    source: str | None = field(default=None, compare=False)
    """The file it was read from, if any."""

    def with_seed(self, seed: int | None) -> SceneSpec:
        """The same scene with the random block's seed replaced (the CLI's --seed)."""
        check_seed(seed)
        if seed is None or self.random is None:
            return self
        return replace(self, random=replace(self.random, seed=seed))

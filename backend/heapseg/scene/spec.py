"""Scene values: frozen, validated, independent of the file they came from."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Literal

Kind = Literal["parcel", "flat", "tube", "mesh"]
KINDS: tuple[Kind, ...] = ("parcel", "flat", "tube", "mesh")
MailClass = Literal["parcel", "flat", "tube"]
CLASSES: tuple[MailClass, ...] = ("parcel", "flat", "tube")

MAX_MASS = 0.45
"""Every object weighs under one pound, as in the paper's experiments."""
FLAT_THICKNESS = (0.002, 0.006)
"""Flats are thin plates, 2 to 6 mm."""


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

    @property
    def mail_class(self) -> MailClass:
        """The kind of mail this object is: a mesh stands for the class its file declares."""
        if self.mesh is not None:
            return self.mesh.cls
        assert self.kind != "mesh"
        return self.kind

    @property
    def dropped(self) -> bool:
        return len(self.position) == 2

    @property
    def half_extents(self) -> tuple[float, float, float]:
        """Half sizes along the object's local axes."""
        if self.kind == "tube":
            length, diameter = self.size
            return (length / 2, diameter / 2, diameter / 2)
        return (self.size[0] / 2, self.size[1] / 2, self.size[2] / 2)


@dataclass(frozen=True)
class RandomSpec:
    """A random heap: `count` objects of a kind mix, poured in waves and left to settle."""

    count: int
    mix: tuple[tuple[MailClass, float], ...] = (("parcel", 0.4), ("flat", 0.4), ("tube", 0.2))
    porous: float = 0.0
    hole: float = 0.0
    cavity: float = 0.0
    seed: int = 0
    spread: float = 0.45
    """Fraction of the tray (per axis) over which objects are poured: smaller piles higher."""


@dataclass(frozen=True)
class SceneSpec:
    """A scene: the tray, explicit objects and an optional random block."""

    name: str
    description: str = ""
    tray_size: tuple[float, float] = (0.60, 0.45)
    settle: bool = True
    objects: tuple[ObjectSpec, ...] = ()
    random: RandomSpec | None = None
    source: str | None = field(default=None, compare=False)
    """The file it was read from, if any."""

    def with_seed(self, seed: int | None) -> SceneSpec:
        """The same scene with the random block's seed replaced (the CLI's --seed)."""
        if seed is None or self.random is None:
            return self
        from dataclasses import replace

        return replace(self, random=replace(self.random, seed=seed))

"""The mail stream: parcels, flats and tubes, their default masses and colours, and random heaps of them."""

from __future__ import annotations

import math

import numpy as np

from heapseg.scene.spec import MAX_MASS, MailClass, ObjectSpec, RandomSpec

DENSITY: dict[MailClass, float] = {MailClass.PARCEL: 250.0, MailClass.FLAT: 650.0, MailClass.TUBE: 220.0}
"""kg/m^3 of the solid that stands for each kind: a packed carton, card and paper, a card tube."""

COLOUR: dict[MailClass, tuple[float, float, float, float]] = {
    MailClass.PARCEL: (0.72, 0.53, 0.32, 1.0),
    MailClass.FLAT: (0.90, 0.90, 0.82, 1.0),
    MailClass.TUBE: (0.85, 0.35, 0.20, 1.0),
}
POROUS_TINT = (0.55, 0.75, 0.55, 1.0)


def volume(obj: ObjectSpec) -> float:
    """Of the bounding solid (a mesh's bounding box): only used for default masses."""
    if obj.kind == MailClass.TUBE:
        length, diameter = obj.size
        return math.pi * (diameter / 2) ** 2 * length
    return obj.size[0] * obj.size[1] * obj.size[2]


def mass_of(obj: ObjectSpec) -> float:
    """The declared mass, or the kind's density times the volume, kept under one pound."""
    if obj.mass is not None:
        return obj.mass
    return float(min(max(DENSITY[obj.mail_class] * volume(obj), 0.01), MAX_MASS * 0.95))


def colour_of(obj: ObjectSpec) -> tuple[float, float, float, float]:
    if obj.porous:
        return POROUS_TINT
    return COLOUR[obj.mail_class]


def sample_objects(spec: RandomSpec, tray_size: tuple[float, float]) -> list[ObjectSpec]:
    """Draw `spec.count` objects with drop positions over the central `spread` of the tray."""
    rng = np.random.default_rng(spec.seed)
    kinds = [k for k, _ in spec.mix]
    weights = np.array([w for _, w in spec.mix], dtype=float)
    weights /= weights.sum()
    hx, hy = tray_size[0] / 2 * spec.spread, tray_size[1] / 2 * spec.spread
    out: list[ObjectSpec] = []
    for i in range(spec.count):
        kind: MailClass = kinds[int(rng.choice(len(kinds), p=weights))]
        size, rpy = _random_shape(kind, rng)
        position = (float(rng.uniform(-hx, hx)), float(rng.uniform(-hy, hy)))
        porous = bool(rng.random() < spec.porous)
        hole = bool(rng.random() < spec.hole)
        cavity = bool(not hole and rng.random() < spec.cavity)
        flexible = spec.flexible and kind == MailClass.FLAT
        out.append(
            ObjectSpec(
                kind,
                size,
                position,
                rpy,
                porous=porous,
                hole=hole,
                cavity=cavity,
                flexible=flexible,
                name=f"{kind}-{i}",
            )
        )
    return out


def _random_shape(
    kind: MailClass, rng: np.random.Generator
) -> tuple[tuple[float, ...], tuple[float, float, float]]:
    yaw = float(rng.uniform(-180, 180))
    if kind == MailClass.PARCEL:
        dims = sorted(
            [rng.uniform(0.06, 0.15), rng.uniform(0.05, 0.11), rng.uniform(0.03, 0.08)], reverse=True
        )
        size = (round(dims[0], 3), round(dims[1], 3), round(dims[2], 3))
        return size, (float(rng.normal(0, 4)), float(rng.normal(0, 4)), yaw)
    if kind == MailClass.FLAT:
        size = (
            round(rng.uniform(0.14, 0.26), 3),
            round(rng.uniform(0.10, 0.17), 3),
            round(rng.uniform(0.003, 0.006), 4),
        )
        return size, (float(rng.normal(0, 3)), float(rng.normal(0, 3)), yaw)
    tube = (round(rng.uniform(0.15, 0.30), 3), round(rng.uniform(0.035, 0.07), 3))
    return tube, (0.0, 0.0, yaw)

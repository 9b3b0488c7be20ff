"""Scene files (`heapseg-scene/1`): what is in the tray before the first Look."""

from heapseg.scene.loader import load_scene, parse_scene
from heapseg.scene.spec import KINDS, ObjectSpec, RandomSpec, SceneSpec

__all__ = ["KINDS", "ObjectSpec", "RandomSpec", "SceneSpec", "load_scene", "parse_scene"]

"""The Look: range image -> surface regions -> On-Top-Of digraph -> scene state.

Pure numpy, OpenCV and networkx: nothing here imports MuJoCo or a web framework, so the pipeline runs on real
range images as well as simulated ones.
"""

from heapseg.perception.draw import draw_regions
from heapseg.perception.image import CameraModel, RangeImage, Workspace
from heapseg.perception.look import LookResult, perceive
from heapseg.perception.params import LookParams
from heapseg.perception.region import Region
from heapseg.perception.state import SceneState, scene_state
from heapseg.vocabulary import Shape

__all__ = [
    "CameraModel",
    "LookParams",
    "LookResult",
    "RangeImage",
    "Region",
    "SceneState",
    "Shape",
    "Workspace",
    "draw_regions",
    "perceive",
    "scene_state",
]

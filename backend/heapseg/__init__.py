"""Heapseg: active scene segmentation of heaps of mail, after Tsikos and Bajcsy (1987-88)."""

import ctypes.util as _ctypes_util
import os as _os

# MuJoCo picks its GL backend at import time: prefer EGL (renders headless on the CPU) where the library
# exists; without it the range sensor falls back to ray casting, which needs no GL at all.
if "MUJOCO_GL" not in _os.environ and _ctypes_util.find_library("EGL"):
    _os.environ["MUJOCO_GL"] = "egl"

__version__ = "0.1.0"

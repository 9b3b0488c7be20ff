"""Loaded before every test module: `heapseg` is imported first, so that it chooses MuJoCo's GL backend (EGL,
headless) before any test module imports `mujoco`, which fixes the backend at its own import."""

import heapseg  # noqa: F401

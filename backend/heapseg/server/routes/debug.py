"""/api/debug: what the 3D view shows, for the end-to-end tests (the browser's WebGL cannot be read back)."""

from __future__ import annotations

from fastapi import APIRouter

from heapseg.server.deps import ViewerDep, ViserDep
from heapseg.server.replies import SelectedInstance, ViewerState

router = APIRouter(prefix="/api/debug", tags=["debug"])


@router.get("/viewer")
def viewer_state(viewer: ViewerDep, viser: ViserDep) -> ViewerState:
    """What the 3D view shows selected, pose updates made, frames forwarded to browsers' 3D views."""
    frames = viser.frames if viser is not None else 0
    if viewer is None:
        return ViewerState(selected=0, instances=[], updates=0, proxied_frames=frames, overlays={})
    return ViewerState(
        selected=viewer.selected,
        instances=[SelectedInstance(**i) for i in viewer.selected_instances()],
        updates=viewer.updates,
        proxied_frames=frames,
        overlays=viewer.overlay_counts(),
    )

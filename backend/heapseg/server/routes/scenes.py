"""/api/scenes: list the scene files, save the heap as it is now as one."""

from __future__ import annotations

from fastapi import APIRouter

from heapseg.server import files
from heapseg.server.bodies import SaveSceneBody
from heapseg.server.deps import SessionDep, SettingsDep, ShippedDep
from heapseg.server.errors import EXISTS, REFUSED
from heapseg.server.replies import FileEntry, SavedScene

router = APIRouter(prefix="/api/scenes", tags=["scenes"], responses=REFUSED)


@router.get("")
def list_scenes(settings: SettingsDep, shipped: ShippedDep) -> list[FileEntry]:
    return files.listing(settings.scenes_dir, shipped.scenes)


@router.post("/save", responses=EXISTS)
def save_scene(
    body: SaveSceneBody, session: SessionDep, settings: SettingsDep, shipped: ShippedDep
) -> SavedScene:
    """Save the heap as it is now as scenes/NAME.yaml (explicit poses: position + rpy, not settled)."""
    name = files.checked_name(body.name)
    text = session.scene_yaml(name)
    path = files.save(settings.scenes_dir, name, text, shipped.scenes, body.overwrite)
    return SavedScene(file=path.name, text=text)

"""Contact overlays: where a resting box touches the floor, and the forces that hold it up."""

from __future__ import annotations

import mujoco
import numpy as np

from heapseg.server.overlays import MAX_LENGTH, NEWTONS_TO_METRES, contacts

XML = """<mujoco><option timestep="0.002"/><worldbody><geom type="plane" size="1 1 .1"/>
<body pos="0 0 0.05"><freejoint/><geom type="box" size=".1 .05 .05" mass="0.4"/></body>
</worldbody></mujoco>"""


def _settled(steps: int) -> tuple[mujoco.MjModel, mujoco.MjData]:
    """The box dropped on the floor after `steps` physics steps, with its contact forces computed."""
    m = mujoco.MjModel.from_xml_string(XML)
    d = mujoco.MjData(m)
    for _ in range(steps):
        mujoco.mj_step(m, d)
    mujoco.mj_forward(m, d)
    return m, d


def test_a_resting_box_has_floor_contacts_carrying_its_weight() -> None:
    m, d = _settled(500)
    c = contacts(m, d)
    assert len(c.points) >= 4
    assert np.allclose(c.points[:, 2], 0.0, atol=2e-3)  # on the floor
    assert np.all(np.abs(c.points[:, 0]) <= 0.1 + 1e-3) and np.all(np.abs(c.points[:, 1]) <= 0.05 + 1e-3)
    total = c.forces.sum(axis=0)  # the floor pushes the box up by its weight, nothing sideways
    assert abs(total[2] - 0.4 * 9.81) < 0.05 * 0.4 * 9.81
    assert np.allclose(total[:2], 0.0, atol=1e-3)
    seg = c.segments
    assert seg.shape[1:] == (2, 3) and len(seg) == len(c.points)
    lengths = np.linalg.norm(seg[:, 1] - seg[:, 0], axis=1)
    expected = np.minimum(np.linalg.norm(c.forces, axis=1) * NEWTONS_TO_METRES, MAX_LENGTH)
    assert np.allclose(lengths, expected, atol=1e-6)


def test_the_limit_caps_how_many_contacts_are_drawn() -> None:
    m, d = _settled(300)
    assert len(contacts(m, d, limit=2).points) == 2

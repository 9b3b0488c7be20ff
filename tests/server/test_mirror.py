"""The live pump's state copy: what it draws is the simulation's state at the last offer, not a torn one."""

from __future__ import annotations

import mujoco
import numpy as np

from heapseg.server.mirror import StateMirror

XML = """<mujoco><worldbody><body name="b" pos="0 0 1"><freejoint/><geom type="box" size=".1 .1 .1"/></body>
<body name="m" mocap="true" pos="1 0 0"><geom type="sphere" size=".05" contype="0" conaffinity="0"/></body>
</worldbody></mujoco>"""


def test_take_returns_the_state_of_the_last_offer_with_positions() -> None:
    m = mujoco.MjModel.from_xml_string(XML)
    d = mujoco.MjData(m)
    mirror = StateMirror(m, hz=1e6)
    assert mirror.take(timeout=0.0) is None  # nothing offered yet
    for _ in range(50):
        mujoco.mj_step(m, d)
    d.mocap_pos[0] = (0.5, 0.2, 0.3)
    mirror.offer(d)
    mujoco.mj_forward(m, d)  # after a step, d's positions lag its qpos by that step
    snapshot_xpos = d.geom_xpos.copy()
    for _ in range(50):  # the simulation goes on; the copy does not
        mujoco.mj_step(m, d)
    drawn = mirror.take(timeout=1.0)
    assert drawn is not None and drawn is not d
    assert np.allclose(drawn.geom_xpos[0], snapshot_xpos[0], atol=1e-9)
    assert not np.allclose(drawn.geom_xpos[0], d.geom_xpos[0])
    assert np.allclose(drawn.geom_xpos[1], (0.5, 0.2, 0.3))  # mocap bodies are copied and placed
    assert mirror.take(timeout=0.0) is None  # one copy is taken once


def test_offers_are_rate_limited_unless_forced() -> None:
    m = mujoco.MjModel.from_xml_string(XML)
    d = mujoco.MjData(m)
    mirror = StateMirror(m, hz=1e-3)  # one offer per 1000 s
    mirror.offer(d)
    assert mirror.take(timeout=0.0) is not None
    mujoco.mj_step(m, d)
    mirror.offer(d)
    assert mirror.take(timeout=0.0) is None
    mirror.offer(d, force=True)
    got = mirror.take(timeout=0.0)
    assert got is not None and got.time == d.time

"""Adds the manipulator to the model: a wrist driven through a mocap weld and an instrumented gripper.

Kinematic tree (all geoms in `GROUP_ROBOT`, which the range sensor ignores)::

    wrist_target (mocap)  ==weld==  wrist (free)
                                      hand (jointless: the wrist force/torque sensor's site, the palm)
                                        jaw_l (slide +y) - pad_l (jointless: jaw force sensor, finger)
                                        jaw_r (slide -y) - pad_r (jointless: jaw force sensor, finger)

A MuJoCo `force`/`torque` sensor at a site reports the force the body's parent exerts on it (and on its
subtree), so a jointless child body between two parts is a force/torque sensor between them. The hand's
origin is the tool mount; the fingertips are `FINGER_TIP` below it, with jaw faces at +-q of each jaw joint
(the opening is q_l + q_r).
"""

from __future__ import annotations

import mujoco

from heapseg.cell.build.groups import GROUP_ROBOT
from heapseg.cell.build.tools import add_tools
from heapseg.cell.config import CellConfig

WRIST_TARGET = "wrist_target"
WRIST = "wrist"
HAND = "hand"
JAWS = ("jaw_l", "jaw_r")
PADS = ("pad_l", "pad_r")
WRIST_WELD = "wrist_weld"
WRIST_SITE = "wrist_ft"
SENSORS = ("wrist_force", "wrist_torque", "pad_l_force", "pad_r_force", "jaw_l_pos", "jaw_r_pos")

PALM_BOTTOM = 0.02
FINGER_LENGTH = 0.09
FINGER_TIP = PALM_BOTTOM + FINGER_LENGTH
"""Metres from the hand origin (tool mount) down to the fingertips."""
FINGER_HALF = (0.012, 0.005)
"""Half length (along the hand's x) and half thickness of a finger."""


def add_robot(spec: mujoco.MjSpec, config: CellConfig) -> None:
    """Add the arm, the gripper, their sensors and actuators, then the tools and their rack."""
    rc = config.robot
    world = spec.worldbody
    target = world.add_body(name=WRIST_TARGET, pos=list(rc.home), mocap=True)
    target.add_geom(
        type=mujoco.mjtGeom.mjGEOM_SPHERE,
        size=[0.01, 0, 0],
        contype=0,
        conaffinity=0,
        rgba=[0.9, 0.2, 0.2, 0.3],
        group=GROUP_ROBOT + 3,
    )
    wrist = world.add_body(name=WRIST, pos=list(rc.home))
    wrist.add_freejoint(name=f"{WRIST}:free")
    wrist.sleep = mujoco.mjtSleepPolicy.mjSLEEP_NEVER
    grey = [0.35, 0.35, 0.4, 1]
    wrist.add_geom(
        name="wrist:link",
        type=mujoco.mjtGeom.mjGEOM_CYLINDER,
        size=[0.025, 0.04, 0],
        pos=[0, 0, 0.045],
        contype=0,
        conaffinity=0,
        mass=0.3,
        rgba=grey,
        group=GROUP_ROBOT,
    )
    hand = wrist.add_body(name=HAND)
    hand.add_site(name=WRIST_SITE, size=[0.01, 0, 0], group=GROUP_ROBOT)
    hand.add_geom(
        name="hand:palm",
        type=mujoco.mjtGeom.mjGEOM_BOX,
        size=[0.025, 0.095, PALM_BOTTOM / 2],
        pos=[0, 0, -PALM_BOTTOM / 2],
        mass=0.25,
        rgba=grey,
        group=GROUP_ROBOT,
    )
    half_travel = rc.max_opening / 2
    for jaw, pad, side in ((JAWS[0], PADS[0], 1.0), (JAWS[1], PADS[1], -1.0)):
        body = hand.add_body(name=jaw, pos=[0, 0, -PALM_BOTTOM])
        body.add_joint(
            name=jaw,
            type=mujoco.mjtJoint.mjJNT_SLIDE,
            axis=[0, side, 0],
            range=[0, half_travel],
            limited=True,
            damping=15.0,
            armature=0.02,
        )
        body.add_geom(
            type=mujoco.mjtGeom.mjGEOM_SPHERE,
            size=[0.006, 0, 0],
            contype=0,
            conaffinity=0,
            mass=0.04,
            group=GROUP_ROBOT,
            rgba=grey,
        )
        finger = body.add_body(name=pad)
        finger.add_site(
            name=f"{pad}_ft", pos=[0, 0, -FINGER_LENGTH / 2], size=[0.005, 0, 0], group=GROUP_ROBOT
        )
        finger.add_geom(
            name=f"{pad}:finger",
            type=mujoco.mjtGeom.mjGEOM_BOX,
            size=[FINGER_HALF[0], FINGER_HALF[1], FINGER_LENGTH / 2],
            pos=[0, side * FINGER_HALF[1], -FINGER_LENGTH / 2],
            mass=0.03,
            condim=4,
            friction=[rc.pad_friction, 0.03, 0.0001],
            rgba=[0.2, 0.2, 0.22, 1],
            group=GROUP_ROBOT,
        )
        act = spec.add_actuator(name=jaw, target=jaw, trntype=mujoco.mjtTrn.mjTRN_JOINT)
        act.set_to_position(kp=rc.jaw_kp)
        act.ctrlrange = [0, half_travel]
        act.ctrllimited = True
        act.forcerange = [-rc.jaw_force_limit, rc.jaw_force_limit]
        act.forcelimited = True
    spec.add_exclude(bodyname1=PADS[0], bodyname2=PADS[1])
    for pad in PADS:
        spec.add_exclude(bodyname1=HAND, bodyname2=pad)
    weld = spec.add_equality(
        name=WRIST_WELD,
        type=mujoco.mjtEq.mjEQ_WELD,
        objtype=mujoco.mjtObj.mjOBJ_BODY,
        name1=WRIST,
        name2=WRIST_TARGET,
    )
    weld.data = [0, 0, 0, 0, 0, 0, 1, 0, 0, 0, 1, 0]
    weld.solref = [0.01, 1.0]
    site = mujoco.mjtObj.mjOBJ_SITE
    spec.add_sensor(name="wrist_force", type=mujoco.mjtSensor.mjSENS_FORCE, objtype=site, objname=WRIST_SITE)
    spec.add_sensor(
        name="wrist_torque", type=mujoco.mjtSensor.mjSENS_TORQUE, objtype=site, objname=WRIST_SITE
    )
    for pad in PADS:
        spec.add_sensor(
            name=f"{pad}_force", type=mujoco.mjtSensor.mjSENS_FORCE, objtype=site, objname=f"{pad}_ft"
        )
    for jaw in JAWS:
        spec.add_sensor(
            name=f"{jaw}_pos",
            type=mujoco.mjtSensor.mjSENS_JOINTPOS,
            objtype=mujoco.mjtObj.mjOBJ_JOINT,
            objname=jaw,
        )
    add_tools(spec, config, HAND, (HAND, *PADS))

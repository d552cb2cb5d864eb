"""A probe hand: a two-finger gripper on a mocap mount, a stand-in manipulator.

Used to test and calibrate objects and the grasp model without a humanoid (tests,
benches). It is not an object kind and never appears in a task file.

Hand frame (the palm body ``<name>``), as the robot's: x is the approach direction
(fingers point along +x), y the axis of a bar held between the fingers, z the closing
direction. Aligning it with a handle's grasp site (``Handle.site``) minus
``GRASP_DEPTH_M`` along x puts the bar between the pads. The
grasp centre, where a bar's axis sits when grasped, is ``GRASP_DEPTH_M`` along x from
the palm origin (site ``<name>/grasp``). Each finger is a pad on a slide joint; joint 0
is fully open (pads ``OPEN_GAP_M`` apart), ``CLOSED_Q_M`` fully closed (pads 4 mm apart).
Position actuators (``kp`` N/m, force limited to ``max_force_n``) drive them against
``FINGER_DAMPING``. A 6-axis
force/torque sensor (``<name>/ft_force``, ``<name>/ft_torque``) at site ``<name>/ft``
measures what the mount exerts on the hand, in the palm frame.
"""

from __future__ import annotations

from dataclasses import dataclass

import mujoco
import numpy as np

from csgc.sim.grasp import FingerDescriptor, HandDescriptor
from csgc.sim.objects.base import add_box

OPEN_GAP_M = 0.10
PAD_HALF_M = (0.03, 0.02, 0.005)
CLOSED_Q_M = OPEN_GAP_M / 2 - 0.002
GRASP_DEPTH_M = 0.06
#: Viscous finger damping (N s/m): at the force limit a finger closes at about 0.2 m/s,
#: slow enough that contacts stop it instead of being tunnelled through.
FINGER_DAMPING = 100.0


@dataclass(frozen=True)
class ProbeHandSpec:
    """Where a probe hand starts: palm position (m) and (w, x, y, z) orientation, world frame."""

    name: str
    xyz: tuple[float, float, float]
    quat: tuple[float, float, float, float] = (1.0, 0.0, 0.0, 0.0)
    kp: float = 2000.0
    max_force_n: float = 20.0
    palm_mass_kg: float = 0.5


def add_probe_hand(spec: mujoco.MjSpec, hand: ProbeHandSpec) -> HandDescriptor:
    """Add a mocap-mounted probe hand to ``spec``; return its grasp descriptor."""
    n = hand.name
    mount = spec.worldbody.add_body(name=f"{n}/mount", mocap=True, pos=list(hand.xyz),
                                    quat=list(hand.quat))
    palm = mount.add_body(name=n, explicitinertial=True, mass=hand.palm_mass_kg,
                          inertia=[1e-3, 1e-3, 1e-3])
    add_box(palm, f"{n}/palm", (0.01, 0.03, OPEN_GAP_M / 2 + 0.01), (0, 0, 0),
            rgba=(0.2, 0.6, 0.3, 1.0))
    palm.add_site(name=f"{n}/ft", size=[0.01, 0.01, 0.01])
    palm.add_site(name=f"{n}/grasp", pos=[GRASP_DEPTH_M, 0, 0], size=[0.005, 0.005, 0.005])
    spec.add_sensor(name=f"{n}/ft_force", type=mujoco.mjtSensor.mjSENS_FORCE,
                    objtype=mujoco.mjtObj.mjOBJ_SITE, objname=f"{n}/ft")
    spec.add_sensor(name=f"{n}/ft_torque", type=mujoco.mjtSensor.mjSENS_TORQUE,
                    objtype=mujoco.mjtObj.mjOBJ_SITE, objname=f"{n}/ft")
    fingers = []
    for label, sy in (("upper", 1), ("lower", -1)):
        finger = palm.add_body(name=f"{n}/finger_{label}", explicitinertial=True, mass=0.1,
                               gravcomp=1.0,
                               inertia=[1e-4, 1e-4, 1e-4],
                               pos=[GRASP_DEPTH_M, 0, sy * (OPEN_GAP_M / 2 + PAD_HALF_M[2])])
        finger.add_joint(name=f"{n}/finger_{label}", type=mujoco.mjtJoint.mjJNT_SLIDE,
                         axis=[0, 0, -sy], range=[0.0, CLOSED_Q_M], damping=FINGER_DAMPING,
                         armature=0.01,
                         limited=mujoco.mjtLimited.mjLIMITED_TRUE)
        pad = add_box(finger, f"{n}/pad_{label}", PAD_HALF_M, (0, 0, 0),
                      rgba=(0.3, 0.8, 0.4, 1.0), friction=[1.0, 0.005, 0.0001])
        # The finger's holder, from the palm to the pad (visual only).
        add_box(finger, f"{n}/holder_{label}", (GRASP_DEPTH_M / 2, 0.01, 0.004),
                (-GRASP_DEPTH_M / 2, 0, 0), solid=False)
        act = spec.add_actuator(name=f"{n}/finger_{label}", target=f"{n}/finger_{label}",
                                trntype=mujoco.mjtTrn.mjTRN_JOINT)
        act.set_to_position(kp=hand.kp)
        act.ctrlrange = [0.0, CLOSED_Q_M]
        act.ctrllimited = mujoco.mjtLimited.mjLIMITED_TRUE
        act.forcerange = [-hand.max_force_n, hand.max_force_n]
        act.forcelimited = mujoco.mjtLimited.mjLIMITED_TRUE
        fingers.append(FingerDescriptor(f"{n}/finger_{label}", (pad.name,), act.name,
                                        open_ctrl=0.0, closed_ctrl=CLOSED_Q_M))
    spec.add_exclude(bodyname1=f"{n}/finger_upper", bodyname2=f"{n}/finger_lower")
    return HandDescriptor(name=n, body=n, fingers=tuple(fingers))


def probe_pose_for_site(model: mujoco.MjModel, data: mujoco.MjData, site: str,
                        back_off_m: float = 0.0) -> tuple[list[float], list[float]]:
    """Mount pose that puts a probe hand's grasp point on a handle's grasp site.

    Returns ``(xyz, quat)`` (m; w, x, y, z; world) with the hand frame aligned to the
    site's grasp frame, moved ``back_off_m`` back along the approach axis.
    """
    sid = model.site(site).id
    rot = data.site_xmat[sid].reshape(3, 3)
    xyz = data.site_xpos[sid] - rot[:, 0] * (GRASP_DEPTH_M + back_off_m)
    quat = np.zeros(4)
    mujoco.mju_mat2Quat(quat, rot.reshape(-1))
    return [float(v) for v in xyz], [float(v) for v in quat]

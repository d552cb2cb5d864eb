"""A door: a leaf on a vertical hinge in a wall opening, with a bar knob on each face.

Object frame (as the task file's ``Door``): origin on the floor under the centre of the
closed leaf, x through the doorway (the robot approaches from -x facing +x), the closed
leaf in the frame's y-z plane, z up. The hinge axis is at y = +width/2 (``hinge_side:
left``) or -width/2 (``right``). The room wall that holds the door runs along y through
the origin; the door asks the world for a :class:`WallOpening` there and adds its own
jambs and lintel.

``hinge_deg`` is the opening angle: 0 closed, positive open, towards +x (``opens: push``)
or -x (``pull``), limited to [0, ``max_open_deg``] (the frame's stop and the mechanical
limit). The knob on each face is a horizontal bar along y of diameter
``knob_diameter_m`` and length ``knob_length_m``, centred ``knob_offset_m`` from the
leaf's free edge and ``knob_height_m`` above the floor, ``knob_standoff_m`` off the face
on a stem: handle ``front`` on -x (robot side), ``back`` on +x (sites
``<name>/knob_front``, ``<name>/knob_back``, with the grasp frame: x towards the leaf,
y along the bar, z up).

Ground truth: viscous ``hinge_damping`` (N m s/rad), Coulomb ``hinge_friction_nm``
(N m, MuJoCo ``frictionloss`` made nearly rigid), a door-closer spring
``hinge_stiffness_nm_per_rad`` towards 0, and the leaf mass ``mass_kg`` (uniform slab).
While the leaf opens faster than ``MOVING_RAD_S`` the world accumulates the true torque
the hinge resists with (friction + damping x rate + spring x angle, N m); its mean is the
truth ``hinge_resistance_nm``, the counterpart of the robot's estimate from its wrist.
The leaf never collides with the walls, jambs or floor (contacts with static geometry
are excluded; the joint limits are the stops), but it does collide with the robot and
the other objects (a cart can hit it).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import mujoco
import numpy as np

from csgc.sim.objects.base import (
    BuiltObject,
    Handle,
    ObjectKind,
    WallOpening,
    add_box,
    add_cylinder,
    body_pose_xyz_yaw,
    box_inertia,
    grasp_frame_quat,
    tight_friction_loss,
    yaw_quat,
)


MOVING_RAD_S = float(np.radians(2.0))
"""The leaf counts as opening above this hinge rate (rad/s), for ``hinge_resistance_nm``."""


@dataclass(frozen=True)
class DoorParams:
    """Geometry (m, deg) and ground truth of a door; frame in the module docstring."""

    xyz: tuple[float, float, float]
    yaw_deg: float
    hinge_damping: float
    hinge_friction_nm: float
    hinge_stiffness_nm_per_rad: float = 0.0
    mass_kg: float = 10.0
    width_m: float = 0.8
    height_m: float = 2.0
    thickness_m: float = 0.04
    hinge_side: str = "left"
    opens: str = "push"
    max_open_deg: float = 100.0
    knob_height_m: float = 0.9
    knob_offset_m: float = 0.07
    knob_diameter_m: float = 0.032
    knob_length_m: float = 0.12
    knob_standoff_m: float = 0.06
    jamb_m: float = 0.05
    gap_m: float = 0.01

    @property
    def hinge_y(self) -> float:
        """y of the hinge axis in the object frame (m)."""
        return self.width_m / 2 if self.hinge_side == "left" else -self.width_m / 2

    @property
    def axis_sign(self) -> float:
        """Sign of the hinge axis along z such that a positive angle opens the door."""
        side = 1.0 if self.hinge_side == "left" else -1.0
        return side * (1.0 if self.opens == "push" else -1.0)


class DoorKind(ObjectKind):
    """The ``door`` kind."""

    kind = "door"
    unrest_hint = ("its leaf swung on its own: check the hinge's sim values (a door closer "
                   "pulls it shut) and that nothing overlaps the leaf")

    def params_from_spec(self, name: str, obj: Any) -> DoorParams:
        """From a ``csgc.spec.models.Door``."""
        return DoorParams(
            xyz=tuple(obj.pose.xyz), yaw_deg=obj.pose.yaw_deg,
            hinge_damping=obj.sim.hinge_damping, hinge_friction_nm=obj.sim.hinge_friction_nm,
            hinge_stiffness_nm_per_rad=obj.sim.hinge_stiffness_nm_per_rad,
            mass_kg=obj.sim.mass_kg, width_m=obj.width_m, height_m=obj.height_m,
            thickness_m=obj.thickness_m, hinge_side=obj.hinge_side, opens=obj.opens,
            max_open_deg=obj.max_open_deg, knob_height_m=obj.knob_height_m,
            knob_offset_m=obj.knob_offset_m,
        )

    def build(self, spec: mujoco.MjSpec, name: str, p: DoorParams) -> BuiltObject:
        yaw = np.radians(p.yaw_deg)
        frame = spec.worldbody.add_body(name=f"{name}/frame", pos=list(p.xyz), quat=yaw_quat(yaw))
        w, h, t, j, gap = p.width_m, p.height_m, p.thickness_m, p.jamb_m, p.gap_m
        grey = (0.7, 0.7, 0.65, 1.0)
        lintel_top = h + gap + j
        for label, sy in (("left", 1), ("right", -1)):
            add_box(frame, f"{name}/jamb_{label}", (0.06, j / 2, lintel_top / 2),
                    (0, sy * (w / 2 + gap + j / 2), lintel_top / 2), rgba=grey)
        add_box(frame, f"{name}/lintel", (0.06, w / 2 + gap + j, j / 2),
                (0, 0, h + gap + j / 2), rgba=grey)

        # The leaf's body frame is on the hinge axis; the leaf extends towards -hinge_y.
        toward_free = -np.sign(p.hinge_y)
        leaf = frame.add_body(
            name=name, pos=[0.0, p.hinge_y, 0.0], explicitinertial=True, mass=p.mass_kg,
            ipos=[0.0, toward_free * w / 2, gap + h / 2],
            inertia=box_inertia(p.mass_kg, (t / 2, w / 2, h / 2)),
        )
        hinge = leaf.add_joint(
            name=f"{name}/hinge", type=mujoco.mjtJoint.mjJNT_HINGE, axis=[0, 0, p.axis_sign],
            damping=p.hinge_damping, frictionloss=p.hinge_friction_nm, armature=0.0,
            stiffness=p.hinge_stiffness_nm_per_rad, springref=0.0,
            limited=mujoco.mjtLimited.mjLIMITED_TRUE, range=[0.0, np.radians(p.max_open_deg)],
        )
        tight_friction_loss(hinge, spec.option.timestep)
        add_box(leaf, f"{name}/leaf", (t / 2, w / 2 - gap, h / 2),
                (0, toward_free * w / 2, gap + h / 2), rgba=(0.6, 0.45, 0.3, 1.0))
        handles = {}
        radius, half_len = p.knob_diameter_m / 2, p.knob_length_m / 2
        knob_y = toward_free * (w - p.knob_offset_m)
        stem_y = knob_y - toward_free * (half_len - radius)  # the bar's end nearer the hinge
        brass = (0.85, 0.75, 0.3, 1.0)
        for side, sx in (("front", -1), ("back", 1)):
            x_bar = sx * (t / 2 + p.knob_standoff_m)
            bar = add_cylinder(leaf, f"{name}/knob_{side}", radius, half_len,
                               (x_bar, knob_y, p.knob_height_m), "y", rgba=brass)
            add_cylinder(leaf, f"{name}/knob_stem_{side}", radius, p.knob_standoff_m / 2,
                         (sx * (t / 2 + p.knob_standoff_m / 2), stem_y, p.knob_height_m), "x",
                         rgba=brass)
            site = leaf.add_site(name=f"{name}/knob_{side}", pos=[x_bar, knob_y, p.knob_height_m],
                                 quat=grasp_frame_quat((-sx, 0, 0), (0, -sx, 0)),
                                 size=[0.01, 0.01, 0.01])
            handles[side] = Handle(side, (bar.name,), site.name, p.knob_diameter_m)
        spec.add_exclude(bodyname1="world", bodyname2=name)
        spec.add_exclude(bodyname1=f"{name}/frame", bodyname2=name)

        c, s = float(np.cos(yaw)), float(np.sin(yaw))
        opening = WallOpening((p.xyz[0], p.xyz[1]), (-s, c), w + 2 * (gap + j), lintel_top)
        return BuiltObject(name=name, kind=self.kind, root_body=f"{name}/frame",
                           bodies=(f"{name}/frame", name), handles=handles,
                           joints=(hinge.name,), openings=(opening,), params=p, grasp_body=name)

    needs_before_step = True

    def before_step(self, model: mujoco.MjModel, data: mujoco.MjData, built: BuiltObject) -> None:
        """Accumulate the hinge's resisting torque (N m) over the steps the leaf opens."""
        st = built.stats
        if "dof" not in st:
            hinge = model.joint(built.joints[0])
            st.update(dof=int(hinge.dofadr[0]), qadr=int(hinge.qposadr[0]),
                      resist_sum=0.0, moving_s=0.0)
        dof = int(st["dof"])
        rate = float(data.qvel[dof])  # the joint's axis is signed so that opening is +
        if rate > MOVING_RAD_S:
            angle = float(data.qpos[int(st["qadr"])])
            resist = (float(model.dof_frictionloss[dof]) + float(model.dof_damping[dof]) * rate
                      + float(model.jnt_stiffness[model.dof_jntid[dof]]) * angle)
            dt = float(model.opt.timestep)
            st["resist_sum"] += resist * dt
            st["moving_s"] += dt

    def truth(self, model: mujoco.MjModel, data: mujoco.MjData, built: BuiltObject) -> dict:
        hinge = model.joint(built.joints[0])
        dof = hinge.dofadr[0]
        st = built.stats
        moving = st.get("moving_s", 0.0)
        return {
            "hinge_resistance_nm": st["resist_sum"] / moving if moving > 0 else None,
            "leaf_inertia_kgm2": _leaf_inertia_about_hinge(model, data, built, hinge.id),
            "hinge_deg": float(np.degrees(data.qpos[hinge.qposadr[0]])),
            "hinge_damping": float(model.dof_damping[dof]),
            "hinge_friction_nm": float(model.dof_frictionloss[dof]),
            "hinge_stiffness_nm_per_rad": float(model.jnt_stiffness[hinge.id]),
            "mass_kg": float(model.body_mass[model.body(built.grasp_body).id]),
            "pose_xyz_yaw": body_pose_xyz_yaw(data, model.body(built.root_body).id),
        }


def _leaf_inertia_about_hinge(model: mujoco.MjModel, data: mujoco.MjData, built: BuiltObject,
                              joint_id: int) -> float:
    """The leaf's moment of inertia (kg m^2) about its hinge axis: the inertia about the
    COM along the axis plus the parallel-axis term (truth, for the estimate's check)."""
    b = model.body(built.grasp_body).id
    axis = data.xaxis[joint_id]
    R = data.ximat[b].reshape(3, 3)
    I_com = R @ np.diag(model.body_inertia[b]) @ R.T
    r = data.xipos[b] - data.xanchor[joint_id]
    r_perp = r - (r @ axis) * axis
    return float(axis @ I_com @ axis + model.body_mass[b] * (r_perp @ r_perp))


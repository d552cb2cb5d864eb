"""A tall shelf: a free box-built cabinet standing on the floor, which slides, tips and pivots.

Object frame: origin at the centre of the shelf's footprint on the floor, x pointing
from the front face to the back (the robot stands at -x and pushes along +x), y left,
z up. The cabinet is ``depth_m`` (x) by ``width_m`` (y) by ``height_m`` (z): a base
plate, two side panels, a back panel, a top and ``n_boards`` shelf boards, all box geoms,
so that its bottom edges and corners are sharp and it can be tipped and pivoted on them.

Two vertical grip bars (diameter ``handle_diameter_m``, length ``handle_length_m``) stand
``handle_standoff_m`` in front of the front face at its side edges (``handle_inset_m``
inside them), centred ``grip_height_m`` above the floor (the task file's
``grasp_height_m``): ``left`` at +y, ``right`` at -y (sites ``<name>/grip_left``,
``<name>/grip_right``, grasp frame: x = +x into the shelf, y up along the bar).

Ground truth: mass ``mass_kg`` at ``com_m`` (object frame) with the inertia of a solid
box of the cabinet's size; floor friction ``friction``: every shelf geom carries it with a contact
priority above the floor's, so a shelf-floor contact uses exactly this coefficient
(MuJoCo otherwise takes the larger of the two). A horizontal push F at height h tips it
about its back bottom edge once F h > m g (depth/2 - com_x), and slides it once
F > friction m g: pushes above h = (depth/2 - com_x) / friction tip it first.

The resistance the robot feels (instantaneous truth, for the evaluation of the push's
resistance estimates; :mod:`csgc.runtime.evaluation` averages it over the ticks the
estimator uses): ``env_force_world_n`` is the total force (N, world) that the static
environment (every geom welded to the world: floor, walls, door frame) applies on the
shelf through contacts, ``env_moment_z_nm`` its moment (N m) about the vertical axis
through the object frame's origin (the footprint centre), ``grip_velocity_world_mps`` the
velocity (m/s, world) of the midpoint of the two grip sites (where the hands push) and
``yaw_rate_rad_s`` the shelf's angular velocity about world z. While the robot tips or
slides the shelf quasi-statically, the hands' horizontal force balances
``env_force_world_n``: that balance is what the estimator measures.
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
    add_box,
    add_cylinder,
    body_pose_xyz_yaw,
    body_tilt_deg,
    box_inertia,
    grasp_frame_quat,
    yaw_quat,
)

#: Contact priority of shelf geoms: above the floor's (0), so their friction is used.
SHELF_CONTACT_PRIORITY = 1


@dataclass(frozen=True)
class ShelfParams:
    """Geometry (m) and ground truth of a shelf; frame in the module docstring."""

    xyz: tuple[float, float, float]
    yaw_deg: float
    mass_kg: float
    friction: float
    com_m: tuple[float, float, float] = (0.0, 0.0, 0.8)
    depth_m: float = 0.4
    width_m: float = 0.8
    height_m: float = 1.6
    panel_m: float = 0.02
    n_boards: int = 3
    grip_height_m: float = 1.0
    handle_length_m: float = 0.2
    handle_diameter_m: float = 0.032
    handle_standoff_m: float = 0.06
    handle_inset_m: float = 0.06


class ShelfKind(ObjectKind):
    """The ``shelf`` kind."""

    kind = "shelf"

    def params_from_spec(self, name: str, obj: Any) -> ShelfParams:
        """From a ``csgc.spec.models.Shelf``: ``size_m`` is [depth, width, height]."""
        return ShelfParams(
            xyz=tuple(obj.pose.xyz), yaw_deg=obj.pose.yaw_deg,
            mass_kg=obj.sim.mass_kg, friction=obj.sim.friction, com_m=tuple(obj.sim.com_m),
            depth_m=obj.size_m[0], width_m=obj.size_m[1], height_m=obj.size_m[2],
            grip_height_m=obj.grasp_height_m,
        )

    def build(self, spec: mujoco.MjSpec, name: str, p: ShelfParams) -> BuiltObject:
        hd, hw, h, t = p.depth_m / 2, p.width_m / 2, p.height_m, p.panel_m
        body = spec.worldbody.add_body(
            name=name, pos=list(p.xyz), quat=yaw_quat(np.radians(p.yaw_deg)),
            explicitinertial=True, mass=p.mass_kg, ipos=list(p.com_m),
            inertia=box_inertia(p.mass_kg, (hd, hw, h / 2)),
        )
        body.add_freejoint(name=f"{name}/free")
        wood = (0.55, 0.4, 0.25, 1.0)
        kw = {"rgba": wood, "friction": [p.friction, 0.005, 0.0001],
              "priority": SHELF_CONTACT_PRIORITY}
        add_box(body, f"{name}/base", (hd, hw, t / 2), (0, 0, t / 2), **kw)
        add_box(body, f"{name}/top", (hd, hw, t / 2), (0, 0, h - t / 2), **kw)
        inner = (h - 2 * t) / 2
        for sy in (-1, 1):
            add_box(body, f"{name}/side{sy:+d}", (hd, t / 2, inner),
                    (0, sy * (hw - t / 2), h / 2), **kw)
        add_box(body, f"{name}/back", (t / 2, hw - t, inner), (hd - t / 2, 0, h / 2), **kw)
        for k in range(1, p.n_boards + 1):
            add_box(body, f"{name}/board{k}", (hd - t, hw - t, t / 2),
                    (-t / 2, 0, k * h / (p.n_boards + 1)), **kw)
        handles = {}
        radius, half_len = p.handle_diameter_m / 2, p.handle_length_m / 2
        x_bar = -hd - p.handle_standoff_m
        for side, sy in (("left", 1), ("right", -1)):
            y_bar = sy * (hw - p.handle_inset_m)
            bar = add_cylinder(body, f"{name}/grip_{side}", radius, half_len,
                               (x_bar, y_bar, p.grip_height_m), "z", rgba=(0.2, 0.2, 0.2, 1),
                               priority=SHELF_CONTACT_PRIORITY)
            for sz in (-1, 1):
                add_box(body, f"{name}/grip_bracket_{side}{sz:+d}",
                        (p.handle_standoff_m / 2, radius, radius),
                        (-hd - p.handle_standoff_m / 2, y_bar,
                         p.grip_height_m + sz * (half_len - radius)), **kw)
            site = body.add_site(name=f"{name}/grip_{side}", pos=[x_bar, y_bar, p.grip_height_m],
                                 quat=grasp_frame_quat((1, 0, 0), (0, 0, 1)),
                                 size=[0.01, 0.01, 0.01])
            handles[side] = Handle(side, (bar.name,), site.name, p.handle_diameter_m)
        return BuiltObject(name=name, kind=self.kind, root_body=name, bodies=(name,),
                           handles=handles, joints=(f"{name}/free",), params=p)

    def truth(self, model: mujoco.MjModel, data: mujoco.MjData, built: BuiltObject) -> dict:
        bid = model.body(built.root_body).id
        base = model.geom(f"{built.name}/base").id
        force, moment_z = environment_wrench(model, data, bid)
        grip = np.zeros(3)
        vel = np.zeros(6)
        for side in ("left", "right"):
            site = model.site(f"{built.name}/grip_{side}").id
            mujoco.mj_objectVelocity(model, data, mujoco.mjtObj.mjOBJ_SITE, site, vel, 0)
            grip += 0.5 * vel[3:]
        return {
            "mass_kg": float(model.body_mass[bid]),
            "com_m": [float(v) for v in model.body_ipos[bid]],
            "friction": float(model.geom_friction[base, 0]),
            "pose_xyz_yaw": body_pose_xyz_yaw(data, bid),
            "tilt_deg": body_tilt_deg(data, bid),
            "env_force_world_n": [float(v) for v in force],
            "env_moment_z_nm": moment_z,
            "grip_velocity_world_mps": [float(v) for v in grip],
            "yaw_rate_rad_s": float(data.cvel[bid][2]),
        }


def environment_wrench(model: mujoco.MjModel, data: mujoco.MjData,
                       body_id: int) -> tuple[np.ndarray, float]:
    """Force (3, N, world) and moment about world z through the body's frame origin (N m)
    that the static environment (geoms of bodies welded to the world) applies on
    ``body_id`` through the active contacts."""
    force = np.zeros(3)
    moment_z = 0.0
    origin = data.xpos[body_id]
    local = np.zeros(6)
    for i in range(data.ncon):
        c = data.contact[i]
        b1, b2 = model.geom_bodyid[c.geom1], model.geom_bodyid[c.geom2]
        if b1 == body_id and model.body_weldid[b2] == 0:
            sign = -1.0  # the contact force acts on geom2's body along +normal: ours is geom1
        elif b2 == body_id and model.body_weldid[b1] == 0:
            sign = 1.0
        else:
            continue
        mujoco.mj_contactForce(model, data, i, local)
        frame = c.frame.reshape(3, 3)  # rows: normal, tangent1, tangent2 (world)
        f = sign * (frame.T @ local[:3])
        force += f
        r = c.pos - origin
        moment_z += float(r[0] * f[1] - r[1] * f[0])
    return force, moment_z

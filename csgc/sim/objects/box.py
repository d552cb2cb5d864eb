"""A rigid box on the floor, with a bar across its -x face: the object of the tumble.

Object frame: origin at the centre of the box's footprint on the floor, x pointing away
from the bar (the robot stands at -x and tips the box about its +x bottom edge), y left,
z up. The box is ``size_m`` = [depth x, width y, height z], one box geom with sharp
edges, so it can stand on a face or on an edge. A horizontal bar (diameter
``BOX_BAR_DIAMETER_M``, along y) lies ``BOX_BAR_STANDOFF_M`` in front of the -x face at
``bar_height_m``, held by two brackets; the grip sites ``<name>/grip_left`` and
``<name>/grip_right`` sit ``BOX_GRIP_Y_M`` either side of the centre line (grasp frame:
x = +x into the box, y along the bar).

Ground truth: mass ``mass_kg`` at ``com_m`` (object frame) with the inertia of a solid
box of the box's size; floor friction ``friction`` on every geom of the box, with a
contact priority above the floor's, so a box-floor contact uses exactly this coefficient.
Tipped about its +x bottom edge, the box balances on that edge at the inclination
``atan((depth/2 - com_x) / com_z)`` (its tipping point).

Truth keys: ``mass_kg``, ``com_m`` (object frame), ``com_height_m`` (COM above the floor
with the box standing, = ``com_m[2]``), ``friction``, ``pose_xyz_yaw`` and ``tilt_deg``
(the angle between the box's z axis and the world's, deg).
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

BOX_CONTACT_PRIORITY = 1
"""Contact priority of the box's geoms: above the floor's (0), so their friction is used."""
BOX_BAR_STANDOFF_M = 0.05
"""The bar's axis lies this far in front of the box's -x face (m)."""
BOX_GRIP_Y_M = 0.15
"""Each grip site lies this far off the box's centre line (m)."""
BOX_BAR_DIAMETER_M = 0.032
"""Diameter of the bar (m): the robot's reference handle (robot.yaml)."""


@dataclass(frozen=True)
class BoxParams:
    """Geometry (m) and ground truth of a box; frame in the module docstring."""

    xyz: tuple[float, float, float]
    yaw_deg: float
    size_m: tuple[float, float, float]
    bar_height_m: float
    mass_kg: float
    com_m: tuple[float, float, float]
    friction: float


class BoxKind(ObjectKind):
    """The ``box`` kind: one free body, the box, its bar and the bar's brackets."""

    kind = "box"

    def params_from_spec(self, name: str, obj: Any) -> BoxParams:
        """From a ``csgc.spec.models.Box``."""
        return BoxParams(tuple(obj.pose.xyz), obj.pose.yaw_deg, tuple(obj.size_m),
                         obj.bar_height_m, obj.sim.mass_kg, tuple(obj.sim.com_m),
                         obj.sim.friction)

    def build(self, spec: mujoco.MjSpec, name: str, p: BoxParams) -> BuiltObject:
        hx, hy, hz = (v / 2 for v in p.size_m)
        body = spec.worldbody.add_body(
            name=name, pos=list(p.xyz), quat=yaw_quat(np.radians(p.yaw_deg)),
            explicitinertial=True, mass=p.mass_kg, ipos=list(p.com_m),
            inertia=box_inertia(p.mass_kg, (hx, hy, hz)))
        body.add_freejoint(name=f"{name}/free")
        kw = {"friction": [p.friction, 0.005, 0.0001], "priority": BOX_CONTACT_PRIORITY}
        add_box(body, f"{name}/body", (hx, hy, hz), (0.0, 0.0, hz),
                rgba=(0.7, 0.55, 0.35, 1.0), **kw)
        x_bar = -hx - BOX_BAR_STANDOFF_M
        r = BOX_BAR_DIAMETER_M / 2
        half_bar = BOX_GRIP_Y_M + 0.06
        bar = add_cylinder(body, f"{name}/bar", r, half_bar, (x_bar, 0.0, p.bar_height_m),
                           "y", rgba=(0.2, 0.2, 0.2, 1.0), priority=BOX_CONTACT_PRIORITY)
        for sy in (-1.0, 1.0):
            add_box(body, f"{name}/bar_bracket{int(sy):+d}", (BOX_BAR_STANDOFF_M / 2, r, r),
                    (-hx - BOX_BAR_STANDOFF_M / 2, sy * (half_bar - r), p.bar_height_m), **kw)
        handles = {}
        for side, sy in (("left", 1.0), ("right", -1.0)):
            site = body.add_site(name=f"{name}/grip_{side}",
                                 pos=[x_bar, sy * BOX_GRIP_Y_M, p.bar_height_m],
                                 quat=grasp_frame_quat((1, 0, 0), (0, 1, 0)),
                                 size=[0.01, 0.01, 0.01])
            handles[side] = Handle(side, (bar.name,), site.name, BOX_BAR_DIAMETER_M)
        return BuiltObject(name=name, kind=self.kind, root_body=name, bodies=(name,),
                           handles=handles, joints=(f"{name}/free",), params=p)

    def truth(self, model: mujoco.MjModel, data: mujoco.MjData, built: BuiltObject) -> dict:
        bid = model.body(built.root_body).id
        geom = model.geom(f"{built.name}/body").id
        com = [float(v) for v in model.body_ipos[bid]]
        return {
            "mass_kg": float(model.body_mass[bid]),
            "com_m": com,
            "com_height_m": com[2],
            "friction": float(model.geom_friction[geom, 0]),
            "pose_xyz_yaw": body_pose_xyz_yaw(data, bid),
            "tilt_deg": body_tilt_deg(data, bid),
        }

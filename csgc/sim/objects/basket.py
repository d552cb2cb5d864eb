"""A basket: an open box shell with two side handles, free to be lifted and carried.

Object frame: origin at the centre of the basket's bottom face, x forward, y left, z up.
The shell is ``length_m`` (x) by ``width_m`` (y) by ``height_m`` (z) with walls
``wall_m`` thick. Two handles stand off the side walls at y = +/- ``handle_spacing_m``/2:
horizontal bars along x of diameter ``handle_diameter_m``, their axes
``handle_height_m`` above the bottom. ``left`` is on +y, ``right`` on -y; sites
``<name>/handle_left`` and ``<name>/handle_right`` sit at their centres with the grasp
frame of a hand coming from outside (x pointing inwards, y along the bar, z up). Under
each handle the side wall has a notch ``handle_length_m`` wide and ``notch_depth_m``
deep, so that fingers closing around the bar from above and below pass through the
wall line (like the hand holes of a crate).

Ground truth: the body's inertial is set explicitly (``explicitinertial``): mass
``mass_kg`` located at ``com_m`` in the object frame; the rotational inertia is that of
a solid box of the shell's outer size about the COM (an approximation: estimators only
use mass and COM).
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
    box_inertia,
    grasp_frame_quat,
    yaw_quat,
)


@dataclass(frozen=True)
class BasketParams:
    """Geometry (m) and ground truth of a basket; frame in the module docstring."""

    xyz: tuple[float, float, float]
    yaw_deg: float
    mass_kg: float
    com_m: tuple[float, float, float]
    length_m: float = 0.4
    width_m: float = 0.4
    height_m: float = 0.25
    wall_m: float = 0.01
    handle_spacing_m: float = 0.45
    handle_height_m: float = 0.25
    handle_length_m: float = 0.14
    notch_depth_m: float = 0.08
    handle_diameter_m: float = 0.032
    friction: float = 0.8

    def __post_init__(self) -> None:
        standoff = (self.handle_spacing_m - self.width_m) / 2
        if standoff < self.handle_diameter_m / 2 + 0.005:
            raise ValueError(f"basket handles {self.handle_spacing_m} m apart do not clear "
                             f"the {self.width_m} m wide basket")


class BasketKind(ObjectKind):
    """The ``basket`` kind."""

    kind = "basket"

    def params_from_spec(self, name: str, obj: Any) -> BasketParams:
        """From a ``csgc.spec.models.Basket``."""
        return BasketParams(
            xyz=tuple(obj.pose.xyz), yaw_deg=obj.pose.yaw_deg,
            mass_kg=obj.sim.mass_kg, com_m=tuple(obj.sim.com_m),
            length_m=obj.size_m[0], width_m=obj.size_m[1], height_m=obj.size_m[2],
            handle_spacing_m=obj.handles.spacing_m, handle_height_m=obj.handles.height_m,
        )

    def build(self, spec: mujoco.MjSpec, name: str, p: BasketParams) -> BuiltObject:
        hl, hw, h, t = p.length_m / 2, p.width_m / 2, p.height_m, p.wall_m
        body = spec.worldbody.add_body(
            name=name, pos=list(p.xyz), quat=yaw_quat(np.radians(p.yaw_deg)),
            explicitinertial=True, mass=p.mass_kg, ipos=list(p.com_m),
            inertia=box_inertia(p.mass_kg, (hl, hw, h / 2)),
        )
        body.add_freejoint(name=f"{name}/free")
        colour = (0.75, 0.55, 0.3, 1.0)
        kw = {"rgba": colour, "friction": [p.friction, 0.005, 0.0001]}
        add_box(body, f"{name}/bottom", (hl, hw, t / 2), (0, 0, t / 2), **kw)
        # Walls stand on the bottom plate (only the plate touches the floor: 4 contacts).
        wall_half, wall_z = (h - t) / 2, t + (h - t) / 2
        for sx in (-1, 1):
            add_box(body, f"{name}/wall_x{sx:+d}", (t / 2, hw, wall_half),
                    (sx * (hl - t / 2), 0, wall_z), **kw)
        # Side walls (+/-y) have a notch under each handle so the fingers can wrap the bar.
        notch_half, notch_bottom = p.handle_length_m / 2, p.handle_height_m - p.notch_depth_m
        radius = p.handle_diameter_m / 2
        bar_half = notch_half + 0.02
        standoff = p.handle_spacing_m / 2 - hw
        handles = {}
        for side, sy in (("left", 1), ("right", -1)):
            y_wall = sy * (hw - t / 2)
            for sx in (-1, 1):
                seg_half = (hl - t - notch_half) / 2
                add_box(body, f"{name}/wall_{side}{sx:+d}", (seg_half, t / 2, wall_half),
                        (sx * (notch_half + seg_half), y_wall, wall_z), **kw)
            add_box(body, f"{name}/wall_{side}_under", (notch_half, t / 2, (notch_bottom - t) / 2),
                    (0, y_wall, (notch_bottom + t) / 2), **kw)
            y_bar = sy * p.handle_spacing_m / 2
            bar = add_cylinder(body, f"{name}/handle_{side}", radius, bar_half,
                               (0, y_bar, p.handle_height_m), "x", rgba=(0.3, 0.2, 0.1, 1))
            for sx in (-1, 1):
                add_box(body, f"{name}/bracket_{side}{sx:+d}", (0.01, standoff / 2, radius),
                        (sx * (bar_half - 0.01), sy * (hw + standoff / 2), p.handle_height_m),
                        rgba=colour)
            site = body.add_site(name=f"{name}/handle_{side}", pos=[0, y_bar, p.handle_height_m],
                                 quat=grasp_frame_quat((0, -sy, 0), (sy, 0, 0)),
                                 size=[0.01, 0.01, 0.01])
            handles[side] = Handle(side, (bar.name,), site.name, p.handle_diameter_m)
        return BuiltObject(name=name, kind=self.kind, root_body=name, bodies=(name,),
                           handles=handles, joints=(f"{name}/free",), params=p)

    def truth(self, model: mujoco.MjModel, data: mujoco.MjData, built: BuiltObject) -> dict:
        bid = model.body(built.root_body).id
        return {
            "mass_kg": float(model.body_mass[bid]),
            "com_m": [float(v) for v in model.body_ipos[bid]],
            "com_world_m": [float(v) for v in data.xipos[bid]],
            "pose_xyz_yaw": body_pose_xyz_yaw(data, bid),
        }

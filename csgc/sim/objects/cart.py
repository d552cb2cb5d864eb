"""A push cart: a deck on four (visual) wheels with a handle bar, rolling on the floor.

Kinematics and the exact resistance
-----------------------------------
The cart body hangs from the world by three joints, in this order: a slide along the
cart's forward axis, a slide along its lateral axis, and a hinge about the vertical
axis through the deck centre. Rolling resistance is MuJoCo Coulomb friction on these
joints (``frictionloss``, made nearly rigid by :func:`tight_friction_loss`):
``resistance_force_n`` (N) on each slide and ``resistance_moment_nm`` (N m) on the
hinge, with no damping. Before every physics step the two slide axes are turned onto
the cart's *current* heading (:meth:`CartKind.before_step` re-expresses position and
velocity in the new axes, so nothing moves). So a horizontal force along the cart's
forward (or lateral) axis moves it exactly when it exceeds ``resistance_force_n``,
whatever its heading; a torque about the vertical turns it exactly above
``resistance_moment_nm``. The law is per axis of the cart (like wheels), not a circle:
a push at 45 deg to the cart's axes meets the resistance on both. The cart does not touch the floor
(wheels are visual, the lowest solid part is ``clearance_m`` above it) and has no
vertical or tilting freedom. A load on its deck changes the inertia and, with
``resistance_scales_with_load``, the resistance: before every step both friction losses
are set to the empty cart's times ``(m g + N_deck) / (m g)``, ``N_deck`` the normal
force that bodies resting on the deck press it with (their contacts with the deck geom,
low-passed with :data:`LOAD_FILTER_S`), as rolling friction grows with the weight on
the wheels. The truth reports the resistance in force at the time it is read.

Object frame: origin on the floor under the deck centre, x forward (away from the
handle), y left, z up. The handle bar is at the back (-x), ``handle_height_m`` above the
floor, along y; hands grip it at y = +/- ``grip_spacing_m``/2 (sites ``<name>/grip_left``
and ``<name>/grip_right``).
"""

from __future__ import annotations

import math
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
    tight_friction_loss,
    yaw_quat,
)

LOAD_FILTER_S = 0.2
"""Time constant (s) of the low-pass on the deck's normal load: contact forces chatter
from step to step; a load put down reaches the resistance within about a second."""


@dataclass(frozen=True)
class CartParams:
    """Geometry (m) and ground truth of a cart; see the module docstring for the frame."""

    xyz: tuple[float, float, float]
    yaw_deg: float
    mass_kg: float
    resistance_force_n: float
    resistance_moment_nm: float
    length_m: float = 0.8
    width_m: float = 0.5
    deck_height_m: float = 0.75
    handle_height_m: float = 0.9
    handle_width_m: float = 0.5
    handle_diameter_m: float = 0.032
    grip_spacing_m: float = 0.4
    clearance_m: float = 0.1
    resistance_scales_with_load: bool = False


class CartKind(ObjectKind):
    """The ``cart`` kind."""

    kind = "cart"

    def params_from_spec(self, name: str, obj: Any) -> CartParams:
        """From a ``csgc.spec.models.Cart``: ``size_m`` gives length and width."""
        return CartParams(
            xyz=tuple(obj.pose.xyz), yaw_deg=obj.pose.yaw_deg,
            mass_kg=obj.sim.mass_kg,
            resistance_force_n=obj.sim.resistance_force_n,
            resistance_moment_nm=obj.sim.resistance_moment_nm,
            length_m=obj.size_m[0], width_m=obj.size_m[1],
            deck_height_m=obj.deck_height_m, handle_height_m=obj.handle_height_m,
            handle_width_m=obj.handle_width_m,
            grip_spacing_m=max(obj.handle_width_m - 0.2, 0.1),
            resistance_scales_with_load=obj.sim.resistance_scales_with_load,
        )

    def build(self, spec: mujoco.MjSpec, name: str, p: CartParams) -> BuiltObject:
        dt = spec.option.timestep
        half_l, half_w = p.length_m / 2, p.width_m / 2
        body = spec.worldbody.add_body(
            name=name, pos=list(p.xyz), quat=yaw_quat(np.radians(p.yaw_deg)),
            explicitinertial=True, mass=p.mass_kg,
            ipos=[0.0, 0.0, p.deck_height_m / 2],
            inertia=box_inertia(p.mass_kg, (half_l, half_w, p.deck_height_m / 2)),
        )
        joints = []
        for suffix, jtype, axis, loss in (
            ("forward", mujoco.mjtJoint.mjJNT_SLIDE, [1, 0, 0], p.resistance_force_n),
            ("lateral", mujoco.mjtJoint.mjJNT_SLIDE, [0, 1, 0], p.resistance_force_n),
            ("yaw", mujoco.mjtJoint.mjJNT_HINGE, [0, 0, 1], p.resistance_moment_nm),
        ):
            joint = body.add_joint(name=f"{name}/{suffix}", type=jtype, axis=axis,
                                   frictionloss=loss, damping=0.0, armature=0.0)
            tight_friction_loss(joint, dt)
            joints.append(joint.name)

        deck_t, post_r = 0.015, 0.015
        blue = (0.25, 0.35, 0.6, 1.0)
        add_box(body, f"{name}/deck", (half_l, half_w, deck_t),
                (0, 0, p.deck_height_m - deck_t), rgba=blue)
        add_box(body, f"{name}/chassis", (half_l, half_w, deck_t),
                (0, 0, p.clearance_m + deck_t), rgba=blue)
        leg_half = (p.deck_height_m - p.clearance_m) / 2
        for sx in (-1, 1):
            for sy in (-1, 1):
                corner = (sx * (half_l - post_r), sy * (half_w - post_r))
                add_box(body, f"{name}/leg_{sx:+d}{sy:+d}", (post_r, post_r, leg_half),
                        (*corner, p.clearance_m + leg_half), rgba=(0.5, 0.5, 0.5, 1))
                add_cylinder(body, f"{name}/wheel_{sx:+d}{sy:+d}", 0.05, 0.02,
                             (*corner, 0.05), "y", solid=False, rgba=(0.1, 0.1, 0.1, 1))
        bar_x = -half_l - 0.05
        radius = p.handle_diameter_m / 2
        post_half = (p.handle_height_m - p.deck_height_m) / 2
        for sy in (-1, 1):  # posts at the bar's ends, from the deck up to the bar
            post_y = sy * (p.handle_width_m / 2 - post_r)
            add_cylinder(body, f"{name}/handle_post_{sy:+d}", post_r, post_half,
                         (bar_x, post_y, p.deck_height_m + post_half), "z")
            add_box(body, f"{name}/handle_bracket_{sy:+d}", (0.025 + post_r, post_r, post_r),
                    (-half_l - 0.025, post_y, p.deck_height_m - post_r))
        bar = add_cylinder(body, f"{name}/handle_bar", radius, p.handle_width_m / 2,
                           (bar_x, 0.0, p.handle_height_m), "y", rgba=(0.8, 0.8, 0.8, 1))
        handles = {}
        for side, sy in (("left", 1), ("right", -1)):
            site = body.add_site(name=f"{name}/grip_{side}",
                                 pos=[bar_x, sy * p.grip_spacing_m / 2, p.handle_height_m],
                                 quat=grasp_frame_quat(approach=(1, 0, 0), bar=(0, 1, 0)),
                                 size=[0.01, 0.01, 0.01])
            handles[side] = Handle(side, (bar.name,), site.name, p.handle_diameter_m)
        return BuiltObject(name=name, kind=self.kind, root_body=name, bodies=(name,),
                           handles=handles, joints=tuple(joints), params=p)

    needs_before_step = True

    @staticmethod
    def deck_load_n(model: mujoco.MjModel, data: mujoco.MjData, deck_geom: int) -> float:
        """Normal force (N) other bodies press the deck geom ``deck_geom`` with, summed
        over its contacts (the vertical part of each contact's normal force)."""
        ncon = data.ncon
        if ncon == 0:
            return 0.0
        contact = data.contact  # (each access of data.contact builds a new view)
        geoms = contact.geom[:ncon]
        rows = np.flatnonzero((geoms[:, 0] == deck_geom) | (geoms[:, 1] == deck_geom))
        if rows.size == 0:
            return 0.0
        total, f6 = 0.0, np.zeros(6)
        frame_z = contact.frame[rows, 2].tolist()
        for i, fz in zip(rows.tolist(), frame_z):
            mujoco.mj_contactForce(model, data, i, f6)
            total += float(f6[0]) * abs(fz)
        return total

    @staticmethod
    def _ids(model: mujoco.MjModel, built: BuiltObject) -> tuple[int, ...]:
        """(forward, lateral, yaw) joint ids, their qpos and dof addresses and the deck
        geom id, looked up by name once and kept in ``built.stats`` (this runs before
        every physics step)."""
        st = built.stats
        if "fwd_jnt" not in st:
            fwd, lat, yaw = (model.joint(j) for j in built.joints)
            st.update(fwd_jnt=int(fwd.id), lat_jnt=int(lat.id), fwd_q=int(fwd.qposadr[0]),
                      lat_q=int(lat.qposadr[0]), yaw_q=int(yaw.qposadr[0]),
                      fwd_v=int(fwd.dofadr[0]), lat_v=int(lat.dofadr[0]),
                      yaw_v=int(yaw.dofadr[0]),
                      deck_geom=int(model.geom(f"{built.name}/deck").id))
        return tuple(int(st[k]) for k in ("fwd_jnt", "lat_jnt", "fwd_q", "lat_q", "yaw_q",
                                          "fwd_v", "lat_v", "yaw_v", "deck_geom"))

    def _scale_resistance(self, model, data, built, fwd_v, lat_v, yaw_v, deck_geom) -> None:
        p = built.params
        load = self.deck_load_n(model, data, deck_geom)
        alpha = min(1.0, model.opt.timestep / LOAD_FILTER_S)
        filtered = built.stats.get("deck_load_n", 0.0)
        filtered += alpha * (load - filtered)
        built.stats["deck_load_n"] = filtered
        weight = p.mass_kg * -float(model.opt.gravity[2])  # the empty cart's (N)
        scale = (weight + filtered) / weight
        model.dof_frictionloss[fwd_v] = p.resistance_force_n * scale
        model.dof_frictionloss[lat_v] = p.resistance_force_n * scale
        model.dof_frictionloss[yaw_v] = p.resistance_moment_nm * scale

    def before_step(self, model: mujoco.MjModel, data: mujoco.MjData, built: BuiltObject) -> None:
        """Turn the slide axes onto the cart's current heading, keeping pose and velocity.

        In the body frame (the cart's initial yaw) the deck centre is at
        ``a_f q_f + a_l q_l``; with the new axes ``(cos h, sin h)`` and
        ``(-sin h, cos h)``, h the hinge angle, the same point and velocity are
        re-expressed by projection.
        """
        fj, lj, qf, ql, qy, vf, vl, vy, deck = self._ids(model, built)
        if built.params.resistance_scales_with_load:
            self._scale_resistance(model, data, built, vf, vl, vy, deck)
        heading = float(data.qpos[qy])
        cf, sf = math.cos(heading), math.sin(heading)
        axes = model.jnt_axis
        ofx, ofy, _ = axes[fj].tolist()
        if abs(cf * ofx + sf * ofy - 1.0) < 1e-12:
            return
        olx, oly, _ = axes[lj].tolist()
        pf, pl = float(data.qpos[qf]), float(data.qpos[ql])
        wf, wl = float(data.qvel[vf]), float(data.qvel[vl])
        px, py = ofx * pf + olx * pl, ofy * pf + oly * pl
        ux, uy = ofx * wf + olx * wl, ofy * wf + oly * wl
        axes[fj] = (cf, sf, 0.0)
        axes[lj] = (-sf, cf, 0.0)
        data.qpos[qf], data.qpos[ql] = px * cf + py * sf, -px * sf + py * cf
        data.qvel[vf], data.qvel[vl] = ux * cf + uy * sf, -ux * sf + uy * cf

    def truth(self, model: mujoco.MjModel, data: mujoco.MjData, built: BuiltObject) -> dict:
        bid = model.body(built.root_body).id
        fwd, _, yaw = (model.joint(j) for j in built.joints)
        return {
            "mass_kg": float(model.body_mass[bid]),
            "resistance_force_n": float(model.dof_frictionloss[fwd.dofadr[0]]),
            "resistance_moment_nm": float(model.dof_frictionloss[yaw.dofadr[0]]),
            "pose_xyz_yaw": body_pose_xyz_yaw(data, bid),
        }

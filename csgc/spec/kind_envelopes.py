"""The built-in object kinds' robot-envelope checks: which of a kind's values meet which
of the robot's ranges (robot.yaml ``envelope``).

Each function is the ``envelope_check`` part of its kind's bundle
(``csgc.object_kinds``) and takes the :class:`~csgc.spec.envelope.ObjectEnvelope` of
one object a task manipulates; it reports through ``o.robot_range``, in the order the
findings are printed. The grasp geometry is that of the kinds' behaviours
(``csgc.strategies.kinds``): the cart's grips sit :data:`CART_GRIP_INSET_M` in from the
handle's ends, the shelf's bars :data:`SHELF_BAR_INSET_M` in from its sides, the box's
bar is held with both hands (dual-arm) or one. Units: metres, kilograms, newtons.
Imports nothing of csgc outside the spec layer.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from csgc.spec.envelope import ObjectEnvelope

CART_GRIP_INSET_M = 0.2
"""The cart's grips are this much shorter than its handle (``object_frames.GRIP_INSET_M``)."""
SHELF_BAR_INSET_M = 0.06
"""The shelf's bars stand this far in from each side (``kinds.shelf.SHELF_BAR_INSET_M``)."""


def door_envelope(o: ObjectEnvelope) -> None:
    """A door: the knob's height (pose z + ``knob_height_m``) against
    ``one_hand_height_m`` for single-arm tasks; for each task with a ``hinge_deg``
    objective, the force on the knob that holds the hinge's friction and closer at that
    angle, ``(hinge_friction_nm + hinge_stiffness_nm_per_rad x angle) / (width_m -
    knob_offset_m)`` per hand, against ``push_force_per_hand_n``."""
    obj, name = o.obj, o.name
    if "single" in o.arms:
        o.robot_range("one_hand_height_m", o.z + obj.knob_height_m,
                      o.base + ("knob_height_m",), f"'{name}': the knob's height")
    radius = obj.width_m - obj.knob_offset_m  # <= 0: a knob off the leaf
    if radius <= 0:
        return
    for ti, task in o.tasks():
        if task.objective.hinge_deg is None:
            continue
        torque = (obj.sim.hinge_friction_nm + obj.sim.hinge_stiffness_nm_per_rad
                  * math.radians(abs(task.objective.hinge_deg)))
        o.robot_range("push_force_per_hand_n", torque / radius / o.hands, o.base + ("sim",),
                      f"'{name}': the force on the knob to turn the hinge to "
                      f"{task.objective.hinge_deg:g} deg (tasks[{ti}])")


def cart_envelope(o: ObjectEnvelope) -> None:
    """A cart: the handle's height (pose z + ``handle_height_m``) against
    ``two_hand_height_m`` (dual-arm) or ``one_hand_height_m`` (single-arm); the grips'
    spread ``handle_width_m`` - :data:`CART_GRIP_INSET_M` against ``front_grip_spread_m``
    (dual-arm); ``sim.resistance_force_n`` per hand against ``push_force_per_hand_n``
    (tasks that push it)."""
    obj, name = o.obj, o.name
    if "dual" in o.arms:
        o.robot_range("two_hand_height_m", o.z + obj.handle_height_m,
                      o.base + ("handle_height_m",), f"'{name}': the handle's height")
        o.robot_range("front_grip_spread_m", obj.handle_width_m - CART_GRIP_INSET_M,
                      o.base + ("handle_width_m",),
                      f"'{name}': the hands' spread on the handle (handle_width_m "
                      f"- {CART_GRIP_INSET_M:g})")
    if "single" in o.arms:
        o.robot_range("one_hand_height_m", o.z + obj.handle_height_m,
                      o.base + ("handle_height_m",), f"'{name}': the handle's height")
    if o.pushed:
        o.robot_range("push_force_per_hand_n", obj.sim.resistance_force_n / o.hands,
                      o.base + ("sim", "resistance_force_n"),
                      f"'{name}': its resistance per hand")


def shelf_envelope(o: ObjectEnvelope) -> None:
    """A shelf: the grips' height (pose z + ``grasp_height_m``) against
    ``two_hand_height_m``; the bars' spread ``size_m[1]`` - 2 x :data:`SHELF_BAR_INSET_M`
    against ``front_grip_spread_m``."""
    obj, name = o.obj, o.name
    o.robot_range("two_hand_height_m", o.z + obj.grasp_height_m,
                  o.base + ("grasp_height_m",), f"'{name}': the grips' height")
    o.robot_range("front_grip_spread_m", obj.size_m[1] - 2 * SHELF_BAR_INSET_M,
                  o.base + ("size_m",),
                  f"'{name}': the hands' spread on its bars (size_m[1] - "
                  f"{2 * SHELF_BAR_INSET_M:g})")


def basket_envelope(o: ObjectEnvelope) -> None:
    """A basket: its handles' height (pose z + ``handles.height_m``) against
    ``side_grip_height_m``, also where each ``place_on`` objective puts it (the
    support's top + ``offset_xyz`` z + ``handles.height_m``); ``handles.spacing_m``
    against ``side_grip_spread_m``; ``sim.mass_kg`` against ``payload_kg``."""
    obj, name = o.obj, o.name
    o.robot_range("side_grip_height_m", o.z + obj.handles.height_m,
                  o.base + ("handles", "height_m"), f"'{name}': the handles' height")
    o.robot_range("side_grip_spread_m", obj.handles.spacing_m,
                  o.base + ("handles", "spacing_m"), f"'{name}': the handles' spacing")
    o.robot_range("payload_kg", obj.sim.mass_kg, o.base + ("sim", "mass_kg"),
                  f"'{name}': its mass")
    for ti, task in o.tasks():
        place = task.objective.place_on
        if place is None:
            continue
        top = o.support_top(place.object)
        if top is None:
            continue
        o.robot_range("side_grip_height_m", top + place.offset_xyz[2] + obj.handles.height_m,
                      ("tasks", ti, "objective", "place_on"),
                      f"'{name}': the handles' height where it is put down")


def box_envelope(o: ObjectEnvelope) -> None:
    """A box: its bar's height (pose z + ``bar_height_m``) against ``two_hand_height_m``
    (dual-arm) or ``one_hand_height_m`` (single-arm), as a cart's handle."""
    obj, name = o.obj, o.name
    if "dual" in o.arms:
        o.robot_range("two_hand_height_m", o.z + obj.bar_height_m,
                      o.base + ("bar_height_m",), f"'{name}': the bar's height")
    if "single" in o.arms:
        o.robot_range("one_hand_height_m", o.z + obj.bar_height_m,
                      o.base + ("bar_height_m",), f"'{name}': the bar's height")

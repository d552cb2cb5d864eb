"""The hands of the Contact-force Controller: the wrist wrenches in the world, the hand
admittance, the hands' nominal frames and the whole-body targets, the hand-force terms
of the ZMP, the finger targets (a mixin of
:class:`csgc.control.controller.ContactForceController`).
"""

from __future__ import annotations

import numpy as np

from csgc.control.footsteps import LEFT, RIGHT
from csgc.control.inputs import HandTarget
from csgc.control.walk_frame import HANDS, walk_frame
from csgc.control.whole_body import WholeBodyTargets
from csgc.control.zmp import GRAVITY


class HandControl:
    """Methods of the controller; see the module docstring."""

    def finger_targets(self) -> dict[str, np.ndarray]:
        """Finger servo targets per hand (rad); open unless the inputs say otherwise."""
        ft = self.inputs.finger_targets or {}
        return {h: np.array(ft[h], dtype=float) if h in ft else self._open_fingers[h].copy()
                for h in HANDS}

    def _hand_nominal(self, h: str, T_walk: np.ndarray) -> np.ndarray:
        """Hand ``h``'s target before the admittance (4x4, a new array): its input target,
        in the world or on ``T_walk``, else its default pose on ``T_walk``."""
        targets = self.inputs.hand_targets or {}
        ht: HandTarget | None = targets.get(h)
        if ht is None:
            return T_walk @ self.default_hands[h]
        return np.array(ht.T, dtype=float) if ht.frame == "world" else T_walk @ ht.T

    def _hand_frame(self, feet_T, com_ref_xy, T_walk=None) -> np.ndarray:
        """The frame the "walk" hand targets ride on: heading of the feet, origin moving
        with the preview COM reference (smooth, unlike the mid-feet point, which moves
        only in single support and would swing the arms' mass against the ZMP)."""
        T = (walk_frame(feet_T[LEFT], feet_T[RIGHT]) if T_walk is None else T_walk).copy()
        # the lean that balances the hand forces is not a hand motion: take it out
        lean = self._comp_lean if self.cfg.hand_force_in_zmp else 0.0
        T[:2, 3] = np.asarray(com_ref_xy)[:2] - lean - T[:2, :2] @ self._com_in_walk
        return T

    def walk_hand_frame(self) -> np.ndarray:
        """The frame ``"walk"`` hand targets ride on now (4x4, controller world): standing,
        the feet's heading with its origin on the COM reference (as the targets are
        solved); walking, the walking frame of the placed feet."""
        feet_T = {s: f.T_world_sole() for s, f in self.feet.items()}
        if self.schedule is None:
            return self._hand_frame(feet_T, np.asarray(self.status.com_ref)[:2])
        return walk_frame(feet_T[LEFT], feet_T[RIGHT])

    def _targets(self, feet_T, com_xy, disp, com_ref_xy=None, T_walk=None) -> WholeBodyTargets:
        if T_walk is None:
            T_walk = walk_frame(feet_T[LEFT], feet_T[RIGHT])
        T_hands = self._hand_frame(feet_T, com_xy if com_ref_xy is None else com_ref_xy, T_walk)
        hands = {}
        for h in HANDS:
            T = self._hand_nominal(h, T_hands)  # (a new array)
            T[:3, 3] += disp[h]
            hands[h] = T
        return WholeBodyTargets(
            T_world_left_foot=feet_T[LEFT], T_world_right_foot=feet_T[RIGHT],
            com_world=np.array([com_xy[0], com_xy[1], self.com_height]),
            R_world_trunk=T_walk[:3, :3], T_world_left_hand=hands["left_hand"],
            T_world_right_hand=hands["right_hand"])

    def _filter_hand_forces(self, est, w) -> None:
        """Wrist forces to the world (measured sensor frames), low-passed twice.

        ``_hand_force_f`` (N, world) is filtered at ``wrench_cutoff_hz``; ``_hand_force_servo``,
        its slower copy at ``hand_force_servo_cutoff_hz``, feeds the servo compensation.
        """
        # (on Python floats: R @ f and the two first-order filters, per hand)
        a, b = self._alpha, self._servo_force_alpha
        for h in HANDS:
            (r00, r01, r02, _), (r10, r11, r12, _), (r20, r21, r22, _), _ = \
                est.frames[self.sensor_frames[h]].tolist()
            wx, wy, wz = np.asarray(w[h][:3], dtype=float).tolist()
            fx, fy, fz_ = self._hand_force_f[h].tolist()
            fx += a * ((r00 * wx + r01 * wy + r02 * wz) - fx)
            fy += a * ((r10 * wx + r11 * wy + r12 * wz) - fy)
            fz_ += a * ((r20 * wx + r21 * wy + r22 * wz) - fz_)
            self._hand_force_f[h] = np.array((fx, fy, fz_))
            sx, sy, sz = self._hand_force_servo[h].tolist()
            self._hand_force_servo[h] = np.array((sx + b * (fx - sx), sy + b * (fy - sy), sz + b * (fz_ - sz)))

    def _hand_admittance(self, t: float, sch) -> tuple[dict[str, np.ndarray], np.ndarray]:
        """Hand admittance on the filtered wrist forces: ``(displacement per hand (3,) m,
        world; each hand's share of the modelled payload weight (3,) N, world)``.

        The force reference is the input's plus the payload share (the modelled payload's
        weight is expected, not a force error). Walking with ``follow_hands``, the
        displacement the modified footsteps carried the hands by is taken out.
        """
        disp = {}
        w_share = np.zeros(3)
        if self._payload is not None:
            w_share[2] = -0.5 * self._payload.mass_kg * GRAVITY
        refs = self.inputs.hand_forces_ref
        for h in HANDS:
            f_ref = (np.asarray(refs[h], dtype=float) + w_share) if h in refs else w_share
            disp[h] = self.admittance[h].update(self._hand_force_f[h], f_ref)
        if sch is not None and self.inputs.follow_hands:
            self._absorb_walk_frame_shift(t)
            disp = {h: self.admittance[h].displacement for h in HANDS}
        return disp, w_share

    def _hand_force_zmp_terms(self, est) -> tuple[float, float, float]:
        """Unfiltered ``(scale, offset x (m), offset y (m))`` of the ZMP reference for the
        hand forces: the hand forces at the measured hand positions, on the ground z = 0
        (:class:`csgc.control.zmp.HandForceZmpCompensation.from_hand_forces`).

        Neutral ``(1, 0, 0)`` when the phase turned the term off (hands holding a
        grounded object). With a payload in the model (its weight is the model's, in the
        COM) only the residual counts: each hand's force minus its share of the modelled
        payload weight (``0.5 m g`` down), i.e. what else pushes on the hands (a carried
        cart's resistance). Wrist torques are left out: the object acts on balance
        through forces at the grasp points.
        """
        if not self.inputs.hand_force_in_zmp:
            return 1.0, 0.0, 0.0
        share_z = 0.0
        if self._payload is not None and self._payload.mass_kg > 0:
            share_z = -0.5 * self._payload.mass_kg * GRAVITY
        # (written out on Python floats: it runs every tick)
        nx = ny = fz_hands = 0.0
        for h in HANDS:
            hx, hy, hz = est.frames[self.frames[h]][:3, 3].tolist()
            fx_, fy_, fz_ = self._hand_force_f[h].tolist()
            fz_ -= share_z
            nx += hz * fx_ - hx * fz_
            ny += hz * fy_ - hy * fz_
            fz_hands += fz_
        mg = self.wb.total_mass * GRAVITY
        return (mg - fz_hands) / mg, -nx / mg, -ny / mg

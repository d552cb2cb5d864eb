"""The joint-overload watch of a manipulation phase (paper Sec. V-C (c), after ref. [10]).

"If joint overload becomes large while executing single-armed manipulation, the system
should switch to more powerful manipulation such as dual-armed manipulation." While a
phase pushes, :class:`OverloadWatch` feeds the arm joints' measured torques
(``ctx.frame.tau``, ``RobotDescription.torque_joints`` order) to the task's
``joint_overload`` estimator, with the joints, fraction and hold time of ``robot.yaml``
``joint_overload`` and the effort limits of the URDF (:attr:`RobotDescription.effort_nm`).

Contract:

- :meth:`OverloadWatch.start` at the phase's ``enter``: the estimator forgets the
  previous phase's samples (its peak is per phase); returns None when the robot has no
  ``joint_overload`` section or no torque sensing (nothing is watched).
- :meth:`OverloadWatch.tick` every tick: returns ``"joint-overload"`` once a watched joint
  is overloaded *and* the phase has a ``joint-overload`` arc (the compiler wires one only
  when a next primitive exists, Fig. 3 (3)); it then sets ``memory.release_reason`` so
  that the retreat answers ``switch``. Without the arc the overload is logged once
  (``joint_overload`` event, ``switch: false``) and the phase goes on.
- :meth:`OverloadWatch.publish` records the phase's peak ratio as the estimate
  ``peak_torque_ratio_<arms>_arm`` (``single`` or ``dual``) and the joint it occurred on.
"""

from __future__ import annotations

from typing import Any

import numpy as np

JOINT_OVERLOAD = "joint-overload"
"""The outcome label of the detector (primitives/push-pull.yaml)."""


class OverloadWatch:
    """Watches the arm joints' torques during one phase (see module docstring)."""

    def __init__(self, estimator: Any) -> None:
        self.estimator = estimator
        self._logged = False

    @classmethod
    def start(cls, ctx: Any) -> "OverloadWatch | None":
        robot = ctx.robot
        cfg = robot.joint_overload
        if cfg is None or not robot.torque_joints:
            return None
        est = ctx.estimator("joint_overload", joints=robot.torque_joints,
                            effort_nm=robot.effort_nm, fraction=cfg.fraction,
                            hold_s=cfg.hold_s, watch=robot.joints_matching(cfg.joints))
        est.reset()
        return cls(est)

    def tick(self, ctx: Any) -> str | None:
        est = self.estimator
        est.update(ctx.t, np.asarray(ctx.frame.tau, dtype=float))
        if not est.overloaded or self._logged:
            return None
        self._logged = True
        e = est.estimate()
        switch = ctx.task.next_phase(ctx.phase.name, JOINT_OVERLOAD) is not None
        ctx.emit(ctx.t, "joint_overload", task=ctx.task.name, joint=e["overload_joint"],
                 onset_s=e["overload_onset_s"], peak_torque_ratio=e["peak_torque_ratio"],
                 fraction=est.fraction, hold_s=est.hold_s, switch=switch)
        if not switch:
            return None
        ctx.memory.release_reason = JOINT_OVERLOAD
        self.publish(ctx)
        return JOINT_OVERLOAD

    def publish(self, ctx: Any) -> None:
        e = self.estimator.estimate()
        if e["peak_torque_ratio"] is None:
            return
        arms = ctx.phase.arms
        ctx.publish(**{f"peak_torque_ratio_{arms}_arm": e["peak_torque_ratio"],
                       f"peak_torque_joint_{arms}_arm": e["peak_torque_joint"]})

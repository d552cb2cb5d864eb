"""The schedule's per-tick queries (bisected) agree with a plain scan of the phases."""

import numpy as np

from csgc.control.footsteps import LEFT, RIGHT, Footstep, StepLimits, plan_to_pose
from csgc.control.walking_schedule import GaitTiming, WalkingSchedule


def _scan_phase_at(sch, t):
    if t <= sch.phases[0].t_start:
        return sch.phases[0]
    for ph in sch.phases:
        if t < ph.t_end:
            return ph
    return sch.phases[-1]


def _scan_feet_at(sch, t):
    feet, swing_side, T_swing = dict(sch.start_feet), None, None
    for ph in sch.phases:
        if ph.swing is None:
            continue
        if t >= ph.t_end:
            feet[ph.swing] = ph.swing_to
        elif t >= ph.t_start:
            swing_side = ph.swing
            T_swing = sch._swing_pose(ph.swing_from, ph.swing_to, (t - ph.t_start) / (ph.t_end - ph.t_start))
            break
        else:
            break
    out = {side: fs.T_world_sole() for side, fs in feet.items()}
    if swing_side is not None:
        out[swing_side] = T_swing
    return out, swing_side, feet


def _scan_planar(sch, t):
    feet = dict(sch.start_feet)
    for ph in sch.phases:
        if ph.swing is not None and t >= ph.t_end:
            feet[ph.swing] = ph.swing_to
    return feet


def test_bisected_queries_match_a_scan_of_the_phases():
    left, right = Footstep(LEFT, 0.0, 0.095, 0.0), Footstep(RIGHT, 0.0, -0.095, 0.0)
    steps = plan_to_pose(left, right, np.array([0.6, 0.1, 0.3]), StepLimits())
    for timing in (GaitTiming(), GaitTiming(double_support_s=0.0, start_delay_s=0.0)):
        sch = WalkingSchedule(left, right, steps, 2.0, timing)
        ends = [ph.t_end for ph in sch.phases]
        times = np.concatenate([np.linspace(1.5, sch.t_end + 0.5, 1500), ends,
                                [sch.phases[0].t_start]])
        for t in times:
            assert sch.phase_at(t) is _scan_phase_at(sch, t)
            feet, swing = sch.feet_at(t)
            ref, ref_swing, _ = _scan_feet_at(sch, t)
            assert swing == ref_swing and list(feet) == list(ref)
            for side in feet:
                assert np.array_equal(feet[side], ref[side])
            assert sch.planar_feet_at(t) == _scan_planar(sch, t)

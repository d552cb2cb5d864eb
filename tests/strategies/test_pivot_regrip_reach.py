"""When the pivot re-grips between steps, and where it walks to (fast, no physics).

The robot re-grips (opens, walks, closes: the costly part of a step) only when the next
step would take a bar beyond the arms' reach slack from where the feet stand; a re-grip
walks to the stance midway through the next planned steps, so that the steps after it
need none.
"""

from __future__ import annotations

import math

from csgc.strategies import pivot
from csgc.strategies.kinds.shelf import ShelfBehaviour, pose_error

MODEL = {"kind": "shelf", "size_m": [0.4, 0.8, 1.6], "grasp_height_m": 1.0,
         "pose": {"xyz": [1.0, 0.0, 0.0], "yaw_deg": 0.0}}
HANDS = ("left_hand", "right_hand")


def _plan(kind, start, goal, n):
    path = kind.pivot_path(start, goal)
    poses, last = [start], None
    for _ in range(n):
        step = kind.plan_pivot_step(MODEL, poses[-1], path, last)
        poses.append(step.pose_after)
        last = step.corner
    return poses


def test_own_stance_is_within_reach_and_a_far_stance_is_not():
    from csgc.strategies.kinds import ObjectBelief

    kind = ShelfBehaviour()
    pose = (1.0, 0.0, 0.0)
    own = kind.stance(MODEL, ObjectBelief(*pose), HANDS)
    assert pivot._within_reach(kind, MODEL, HANDS, own, [pose])
    back = (own[0] - pivot.REACH_SLACK_M - 0.02, own[1], own[2])
    assert not pivot._within_reach(kind, MODEL, HANDS, back, [pose])
    turned = (own[0], own[1], own[2] + pivot.REACH_SLACK_RAD + 0.05)
    assert not pivot._within_reach(kind, MODEL, HANDS, turned, [pose])


def test_straight_push_away_zig_zags_in_big_steps_within_reach():
    """The paper's move (0.45 m straight away from the robot) is a zig-zag: the corners
    alternate, the yaw swings within the planner's swing of the heading (never the same
    way twice), every step but the first half step and the last moves the shelf at
    least 0.09 m and turns it 12 deg or more, the last lands on the goal (not on the
    tolerance's edge); the stance amid a step's start and the two poses after it has all
    three within reach, the stance of its start pose does not (the reach, not the planner,
    is what makes the robot re-grip, once every two steps)."""
    from csgc.strategies.kinds import ObjectBelief

    kind = ShelfBehaviour()
    start, goal = (1.0, 0.0, 0.0), (1.45, 0.0, 0.0)
    poses = _plan(kind, start, goal, 6)
    path = kind.pivot_path(start, goal)
    corners, last = [], None
    for p in poses[:-1]:
        step = kind.plan_pivot_step(MODEL, p, path, last)
        corners.append(step.corner)
        last = step.corner
    assert all(a != b for a, b in zip(corners, corners[1:])), corners
    assert all(abs(p[2]) <= kind.swing_rad + 1e-9 for p in poses), poses
    for a, b in zip(poses[1:4], poses[2:5]):
        d, turn = pose_error(a, b)
        assert d >= 0.09 and math.degrees(turn) >= 12.0, (a, b)
    d, turn = pose_error(poses[-1], goal)
    assert d < 0.015 and math.degrees(turn) < 2.5, poses[-1]
    mid = pivot._regrip_stance_for(kind, MODEL, HANDS, poses[1:4])
    assert pivot._within_reach(kind, MODEL, HANDS, mid, poses[1:4])
    before = kind.stance(MODEL, ObjectBelief(*poses[1]), HANDS)
    assert not pivot._within_reach(kind, MODEL, HANDS, before, poses[1:3])


def test_planner_keeps_to_the_allowed_steps():
    """With a reach predicate, the planner returns only steps it accepts, the largest
    useful one, or None."""
    kind = ShelfBehaviour()
    start, goal = (1.0, 0.0, 0.0), (1.45, 0.0, 0.0)
    path = kind.pivot_path(start, goal)
    free = kind.plan_pivot_step(MODEL, start, path)
    limit = 0.6 * abs(free.turn_rad)
    step = kind.plan_pivot_step(MODEL, start, path,
                                allowed=lambda p: abs(p[2] - start[2]) <= limit + 1e-9)
    assert step is not None and kind.min_turn_rad <= abs(step.turn_rad) <= limit + 1e-9
    assert kind.plan_pivot_step(MODEL, start, path, allowed=lambda p: False) is None

"""The odometry map: heading drift integrated about where the robot stood as it turned."""

import math
from types import SimpleNamespace

import pytest

from csgc.strategies import motion
from csgc.strategies.kinds import ObjectBelief
from csgc.strategies.odometry_map import OdometryMap, phase_holds_object
from csgc.strategies.walk_path import room_walls, walls_in_odometry


@pytest.fixture
def robot(monkeypatch):
    """A robot whose IMU drift and mid-feet point the test sets."""
    state = SimpleNamespace(drift=0.0, feet=(0.0, 0.0, 0.0), walking=False)
    monkeypatch.setattr(motion, "heading_drift", lambda ctx: state.drift)
    monkeypatch.setattr(motion, "mid_feet_pose", lambda ctx: state.feet)
    return state


def test_drift_acquired_at_one_stance_turns_the_world_about_that_stance(robot):
    omap = OdometryMap()
    shelf = ObjectBelief(5.0, 0.35, math.pi / 2)
    door = ObjectBelief(7.0, 0.0, 0.0)
    ctx = SimpleNamespace(beliefs={"shelf": shelf, "door": door},
                          port=robot)
    robot.feet = (5.0, -0.3, math.pi / 2)
    for k in range(1, 41):  # the feet twist 8 deg in small steps while pushing the shelf
        robot.drift = math.radians(0.2 * k)
        omap.update(ctx, held="shelf")
    robot.feet = (2.0, 0.0, 0.0)  # ...then the robot walks away: nothing more turns
    omap.update(ctx)
    a = -math.radians(8.0)
    expected = (5.0 + math.cos(a) * 2.0 - math.sin(a) * 0.3,
                -0.3 + math.sin(a) * 2.0 + math.cos(a) * 0.3)
    assert (door.x, door.y) == pytest.approx(expected, abs=1e-9)
    assert door.yaw == pytest.approx(a)
    assert omap.to_odometry(7.0, 0.0, 0.0) == pytest.approx((door.x, door.y, door.yaw))
    assert door.heading_drift_rad == pytest.approx(math.radians(8.0))
    # the held shelf's belief follows the hands, not the map
    assert (shelf.x, shelf.y, shelf.yaw) == (5.0, 0.35, math.pi / 2)
    # a later heading re-location of the door finds nothing left to correct
    assert motion.relocalise_by_heading(ctx, door) == pytest.approx(0.0)


def test_world_and_odometry_round_trip(robot):
    omap = OdometryMap()
    ctx = SimpleNamespace(beliefs={}, port=robot)
    robot.feet, robot.drift = (1.0, 2.0, 0.0), 0.3
    omap.update(ctx)
    p = (3.0, -1.0, 0.5)
    assert omap.to_world(*omap.to_odometry(*p)) == pytest.approx(p)
    assert omap.to_odometry(1.0, 2.0, 0.0)[:2] == pytest.approx((1.0, 2.0))  # the pivot


def test_holding_phases():
    assert phase_holds_object("dual-pivot/dbl-f2-manip")
    assert phase_holds_object("dbl-f->sep2")
    assert phase_holds_object("co-manip")
    assert not phase_holds_object("sep1-manip")
    assert not phase_holds_object("dual-push-pull/sep1->dbl-f")
    assert not phase_holds_object(None)


def test_walls_follow_the_map_and_keep_the_doorway(robot):
    room = SimpleNamespace(min_xy_m=(-1.0, -3.0), max_xy_m=(7.0, 3.0), wall_height_m=2.5)
    door_model = {"kind": "door", "width_m": 0.9, "thickness_m": 0.04, "hinge_side": "left",
                  "opens": "push"}
    omap = OdometryMap()
    door = ObjectBelief(7.0, 0.0, 0.0)
    ctx = SimpleNamespace(beliefs={"door": door}, odometry_map=omap, room=room,
                          port=robot)
    robot.feet, robot.drift = (5.0, 0.0, 0.0), math.radians(8.0)
    omap.update(ctx)
    walls = walls_in_odometry(ctx, [(door_model, door)])
    plain = room_walls(room, [(door_model, ObjectBelief(7.0, 0.0, 0.0))])
    assert len(walls) == len(plain)  # the east wall is still cut in two by the doorway
    for w, p in zip(walls, plain):
        assert (w.x, w.y, w.yaw) == pytest.approx(omap.to_odometry(p.x, p.y, p.yaw))
    # without the map the turned door no longer lies on its wall: no doorway
    assert len(room_walls(room, [(door_model, door)])) == len(plain) - 1


def test_a_walk_turns_the_world_once_where_it_stops(robot):
    omap = OdometryMap()
    door = ObjectBelief(7.0, 0.0, 0.0)
    ctx = SimpleNamespace(beliefs={"door": door}, port=robot)
    robot.walking = True
    for k in range(50):  # the trunk swings +-2 deg with each step on the way
        robot.feet = (1.0 + 0.04 * k, 0.05 * (-1) ** k, 0.0)
        robot.drift = math.radians(2.0 * (-1) ** k + 0.02 * k)
        assert omap.update(ctx) == 0.0
    robot.walking, robot.feet, robot.drift = False, (3.0, 0.0, 0.0), math.radians(1.0)
    a = omap.update(ctx)
    assert a == pytest.approx(-math.radians(1.0))
    expected = (3.0 + math.cos(a) * 4.0, math.sin(a) * 4.0)
    assert (door.x, door.y) == pytest.approx(expected)

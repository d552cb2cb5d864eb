"""The video's follow camera stays inside the room's walls (a camera behind a wall would
show the wall), keeps its preferred view when it fits, and follows held objects."""

from __future__ import annotations

import math

import numpy as np
import pytest

from csgc.video.render import (CAMERA_DISTANCE_M, CAMERA_OFFSETS_DEG, FollowCamera,
                               drawing_size, free_distance)

ROOM = {"min_xy_m": [-1.0, -2.0], "max_xy_m": [1.5, 2.0]}  # tasks/door-open.yaml's


def _camera_xy(cam) -> np.ndarray:
    az, el = math.radians(cam.azimuth), math.radians(cam.elevation)
    return np.asarray(cam.lookat[:2]) - cam.distance * math.cos(el) * np.array(
        [math.cos(az), math.sin(az)])


def test_free_distance_to_the_walls():
    # looking along +x (azimuth 0) the camera goes back toward -x: 1 m + 0.8 m to the wall
    el = 0.0
    assert free_distance(np.array([0.8, 0.0]), 0.0, el, ROOM) == pytest.approx(1.6)
    assert free_distance(np.array([0.0, 0.0]), 90.0, el, ROOM) == pytest.approx(1.8)
    assert free_distance(np.array([0.0, 0.0]), 0.0, el, None) == math.inf
    assert free_distance(np.array([0.0, 0.0]), 0.0, -60.0, ROOM) == pytest.approx(0.8 / 0.5)


def test_the_camera_stays_in_the_room_facing_the_door():
    cam = FollowCamera(ROOM)
    robot, heading = np.array([1.0, 0.0, 0.8]), 0.0  # at the door, facing the wall at x 1.5
    for _ in range(300):  # 10 s of frames: the smoothing settles
        c = cam.update(robot, heading, [], 1 / 30)
    xy = _camera_xy(c)
    lo, hi = np.array(ROOM["min_xy_m"]), np.array(ROOM["max_xy_m"])
    assert np.all(xy > lo) and np.all(xy < hi), xy
    assert cam.offset != CAMERA_OFFSETS_DEG[0]  # the preferred front-right view is outside
    assert c.distance >= 1.2


def test_open_floor_keeps_the_preferred_view_and_frames_what_is_held():
    cam = FollowCamera(None)
    robot = np.array([0.0, 0.0, 0.8])
    c = cam.update(robot, math.radians(30.0), [], 1 / 30)
    assert c.azimuth == pytest.approx(30.0 + CAMERA_OFFSETS_DEG[0])
    assert c.distance == pytest.approx(CAMERA_DISTANCE_M)
    for _ in range(200):
        c = cam.update(robot, math.radians(30.0), [np.array([1.0, 0.0, 0.0])], 1 / 30)
    assert c.lookat[0] == pytest.approx(0.5, abs=0.01)  # between robot and cart
    assert c.distance == pytest.approx(CAMERA_DISTANCE_M + 0.5, abs=0.01)


def test_drawing_size_is_even():
    assert drawing_size((1280, 720), 0.75) == (960, 540)
    assert drawing_size((1280, 720), 1.0) == (1280, 720)
    w, h = drawing_size((650, 366), 0.5)
    assert w % 2 == 0 and h % 2 == 0


def test_an_object_between_camera_and_robot_shortens_the_view(tmp_path):
    """The paper room's shelf stands at (5.0, 0.35); looking at a point 1 m on its -x
    side from the +x side, the ray back to the camera meets the shelf; from the other
    side it is clear (to the room's wall, which the room check handles)."""
    from pathlib import Path

    from csgc.compiler import CompileContext, load_checked
    from csgc.robots import load_robot
    from csgc.runtime.replay_log import ReplayRecorder, read_replay
    from csgc.sim.world import build_world
    from csgc.video.scene import ReplayScene

    root = Path(__file__).resolve().parents[2]
    spec = load_checked(root / "tasks" / "paper-experiment.yaml", (),
                        CompileContext.default()).model
    world = build_world(spec.objects, load_robot(spec.robot), room=spec.room)
    rec = ReplayRecorder(tmp_path, world, spec, rate_hz=30.0)
    rec.record(0.0)
    rec.close()
    scene = ReplayScene(read_replay(tmp_path))
    scene.pose(0)
    lookat = np.array([4.0, 0.35, 0.85])
    # azimuth 180: the camera looks toward -x, so it sits on the +x side, behind the shelf
    blocked = scene.occluder(lookat, 180.0, -26.0)
    assert 0.3 < blocked < 1.2  # the shelf's near face is ~0.8 m away along the ray
    assert scene.occluder(lookat, 0.0, -26.0) > 3.0  # toward -x: nothing but the far wall
    scene.set_held(("shelf",))  # a held object is in the picture, not in the way
    assert scene.occluder(lookat, 180.0, -26.0) > 1.2

"""The truth-side objective check used in the summary."""

import pytest

from csgc.runtime.evaluation import objective_check
from csgc.spec.models import Objective


def _obj(**kw):
    return Objective.model_validate(kw)


def test_move_by_in_world_and_object_frames():
    start = {"pose_xyz_yaw": [1.0, 0.0, 0.0, 90.0]}
    end = {"pose_xyz_yaw": [1.02, 1.5, 0.0, 91.0]}
    world = objective_check(_obj(move_by={"xyz": [0.0, 1.5, 0.0]}), start, end, {})
    assert world["position_error_m"] == pytest.approx(0.02) and world["met"]
    obj = objective_check(_obj(move_by={"xyz": [1.5, 0.0, 0.0], "frame": "object"}),
                          start, end, {})
    assert obj["position_error_m"] == pytest.approx(0.02, abs=1e-9)
    far = objective_check(_obj(move_by={"xyz": [1.5, 0.0, 0.0]}), start, end, {})
    assert not far["met"] and far["position_error_m"] > 1.0


def test_hinge_and_pose_and_velocity():
    h = objective_check(_obj(hinge_deg=70.0, tolerance_deg=5.0), {}, {"hinge_deg": 66.0}, {})
    assert h["angle_error_deg"] == pytest.approx(4.0) and h["met"]
    p = objective_check(_obj(pose={"xyz": [2.0, 1.0, 0.0], "yaw_deg": 90.0}),
                        {"pose_xyz_yaw": [0, 0, 0, 0]}, {"pose_xyz_yaw": [2.0, 1.0, 0, 80.0]}, {})
    assert p["angle_error_deg"] == pytest.approx(10.0) and not p["met"]
    v = objective_check(_obj(velocity={"vx_mps": 0.1, "after_s": 10.0}),
                        {"pose_xyz_yaw": [0, 0, 0, 0]}, {"pose_xyz_yaw": [0.99, 0, 0, 0]}, {})
    assert v["distance_m"] == pytest.approx(0.99) and v["met"]


def test_place_on_needs_the_object_off_the_floor_near_the_target():
    cart = {"pose_xyz_yaw": [1.0, -1.0, 0.0, 90.0]}
    on = objective_check(_obj(place_on={"object": "cart", "offset_xyz": [0.0, 0.2, 0.0]}),
                         {}, {"pose_xyz_yaw": [0.8, -1.0, 0.8, 90.0]}, {"cart": cart})
    assert on["position_error_m"] == pytest.approx(0.0, abs=1e-9) and on["met"]
    floor = objective_check(_obj(place_on={"object": "cart"}), {},
                            {"pose_xyz_yaw": [1.0, -1.0, 0.0, 90.0]}, {"cart": cart})
    assert not floor["met"]
    # the task's own tolerance decides (default 3 cm): 5 cm off the place is not met
    off = objective_check(_obj(place_on={"object": "cart", "offset_xyz": [0.0, 0.2, 0.0]}),
                          {}, {"pose_xyz_yaw": [0.8, -0.95, 0.8, 90.0]}, {"cart": cart})
    assert off["position_error_m"] == pytest.approx(0.05) and not off["met"]


def test_loads_and_room_check_follows_what_rode_on_the_object_and_where_it_ended():
    from types import SimpleNamespace

    from csgc.runtime.evaluation import loads_and_room_check

    room = SimpleNamespace(min_xy_m=(-1.0, -3.0), max_xy_m=(7.0, 3.0))
    start = {"cart": {"pose_xyz_yaw": [2.5, 0.0, 0.0, 0.0]},
             "basket": {"pose_xyz_yaw": [2.5, -0.05, 0.75, 90.0]},
             "shelf": {"pose_xyz_yaw": [5.0, 0.8, 0.0, 90.0]}}
    end = {"cart": {"pose_xyz_yaw": [7.5, 0.0, 0.0, 0.0]},
           "basket": {"pose_xyz_yaw": [7.5, -0.04, 0.75, 90.0]},
           "shelf": {"pose_xyz_yaw": [5.0, 0.8, 0.0, 90.0]}}
    out = loads_and_room_check("cart", (0.8, 0.5, 0.75), start, end, room)
    assert out == {"loads": {"basket": True}, "outside_room": True}
    # 5 cm short: the back of the footprint is still in the wall
    end["cart"]["pose_xyz_yaw"][0] = 7.4
    end["basket"]["pose_xyz_yaw"][0] = 7.4
    assert loads_and_room_check("cart", (0.8, 0.5, 0.75), start, end, room)["outside_room"] is False
    # the basket fell off on the way
    end["basket"]["pose_xyz_yaw"] = [6.0, 0.4, 0.12, 30.0]
    assert loads_and_room_check("cart", (0.8, 0.5, 0.75), start, end, room)["loads"] == {"basket": False}


def test_the_truth_of_an_obstacle_estimate_is_the_nearest_point_of_the_placed_boxes():
    from csgc.runtime.evaluation import nearest_obstacle_point

    boxes = [{"xyz": [1.9, 0.1, 0.0], "yaw_deg": 0.0, "size_m": [0.3, 0.3, 0.5]},
             {"xyz": [5.0, 0.0, 0.0], "yaw_deg": 45.0, "size_m": [0.2, 0.2, 0.5]}]
    assert nearest_obstacle_point([1.73, -0.06], boxes) == pytest.approx([1.75, -0.05])
    assert nearest_obstacle_point([1.9, 0.0], boxes) == pytest.approx([1.9, 0.0])  # inside
    # the turned box: its corner along world x
    assert nearest_obstacle_point([4.0, 0.0], boxes) == pytest.approx([5.0 - 0.1 * 2 ** 0.5, 0.0])

"""Print the reach's walk plans (csgc.strategies.walk_path) for the paper experiment's walks.

Usage: python bench/walk_paths.py [FILE]   (default tasks/paper-experiment.yaml)

Pure geometry, no simulator: the room and the robot-visible models of FILE, the beliefs
set to the poses each walk starts from (world frame, m, deg): the cart at (2.5, 0) after
task 1, the basket on it after task 2, the shelf at (5.0, 0.35) yaw 90 and, after task
3, at (5.0, 0.8). Per walk: the path (xy), the walks (x, y, yaw) with their footstep
counts (the footstep planner's rule), the nearest obstacles along the path, and the
planning time; or the obstacles that close the way.
"""

from __future__ import annotations

import math
import sys
import time
from types import SimpleNamespace

import numpy as np

from csgc.spec.loader import load_task_file
from csgc.strategies.kinds import ObjectBelief, behaviour_for
from csgc.strategies.walk_path import (
    _Arrays,
    _segment_distances,
    plan_walk,
    walk_steps,
    world_obstacles,
)

HANDS = ("left_hand", "right_hand")


def main(path: str = "tasks/paper-experiment.yaml") -> None:
    model = load_task_file(path).model
    objects = {n: o.known_model() for n, o in model.objects.items()}
    base = {n: ObjectBelief.from_model(m) for n, m in objects.items()}

    def beliefs(**poses):
        out = {n: ObjectBelief(b.x, b.y, b.yaw, b.z) for n, b in base.items()}
        for n, (x, y, yaw_deg, *z) in poses.items():
            out[n] = ObjectBelief(x, y, math.radians(yaw_deg), z[0] if z else out[n].z)
        return out

    def stance(name, bel):
        return tuple(behaviour_for(objects[name]["kind"]).stance(objects[name], bel[name], HANDS))

    def show(title, task_object, start, goal, bel):
        ctx = SimpleNamespace(objects=objects, beliefs=bel, object_name=task_object,
                              room=model.room, odometry_map=None)
        obs = world_obstacles(ctx)
        t0 = time.perf_counter()
        plan = plan_walk(start, goal, obs)
        ms = 1000.0 * (time.perf_counter() - t0)
        print(f"\n{title} [{task_object}]: ({start[0]:.2f}, {start[1]:.2f}, "
              f"{math.degrees(start[2]):.0f} deg) -> ({goal[0]:.2f}, {goal[1]:.2f}, "
              f"{math.degrees(goal[2]):.0f} deg), planned in {ms:.0f} ms")
        if plan.blocked:
            print("  blocked by", plan.blocked_by)
            return
        print("  path:", " -> ".join(f"({x:.2f}, {y:.2f})" for x, y in plan.path),
              f"({plan.length_m:.2f} m)")
        here, total = start, 0
        for t in plan.targets:
            n = walk_steps(here, t)
            total += n
            print(f"  walk to ({t[0]:.2f}, {t[1]:.2f}, {math.degrees(t[2]):.0f} deg): {n} steps")
            here = t
        print(f"  {total} steps (the straight walk: {walk_steps(start, goal)})")
        pts = np.array(plan.path)
        near = _segment_distances(pts[:-1], pts[1:], _Arrays(obs)).min(axis=0)
        order = np.argsort(near)[:4]
        print("  nearest:", ", ".join(f"{obs[i].name} {near[i]:.2f} m (keeps "
                                      f"{obs[i].clearance:.2f})" for i in order))

    shelf_1, shelf_2 = (5.0, 0.35, 90.0), (5.0, 0.8, 90.0)
    cart_1, basket_2 = (2.5, 0.0, 0.0), (2.5, 0.0, 0.0, 0.75)
    b = beliefs(shelf=shelf_1)
    show("task 1: origin -> cart stance", "cart", (0.0, 0.0, 0.0), stance("cart", b), b)
    b = beliefs(shelf=shelf_1, cart=cart_1)
    show("task 2: behind the pushed cart -> basket stance", "basket", (1.8, 0.0, 0.0),
         stance("basket", b), b)
    b = beliefs(shelf=shelf_1, cart=cart_1, basket=basket_2)
    show("task 3: beside the cart after placing -> shelf stance", "shelf",
         (2.5, -0.65, math.pi / 2), stance("shelf", b), b)
    show("task 3 -> 4: shelf stance -> door stance", "door", (5.0, -0.3, math.pi / 2),
         (6.4, -0.4, 0.0), b)
    b = beliefs(shelf=shelf_2, cart=cart_1, basket=basket_2)
    show("task 4 (shelf moved): shelf stance -> door stance", "door",
         (5.0, 0.15, math.pi / 2), stance("door", b), b)
    show("task 5: door stance -> behind the cart", "cart", (6.4, -0.4, 0.0),
         (1.8, 0.0, 0.0), b)


if __name__ == "__main__":
    main(*sys.argv[1:2])

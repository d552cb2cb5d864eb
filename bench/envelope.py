"""The robot's envelope: how high, how wide and how far its hands reach, what it carries
and pushes, found by binary search with the whole-body IK and short closed-loop checks.

    python bench/envelope.py                 # every range, prints a table and robot.yaml lines
    python bench/envelope.py --only one_hand_height_m --json

Hand ranges (heights, spreads, reach): the hands' targets are the grasp frames of the
object kind's behaviour at its stance, in the walking frame (origin between the feet on
the floor, x forward), with one parameter varied:

* ``one_hand_height_m``: the right hand on a door knob, ``DoorBehaviour.reach_m`` ahead
  and ``lateral_m`` to the right, approaching +x, the bar horizontal (y); the height varies;
* ``two_hand_height_m``: both hands on a cart handle 0.30 m apart (the bundled cart's
  grips), ``ObjectBehaviour.reach_m`` ahead; the height varies;
* ``side_grip_height_m``: both hands on a basket's side bars 0.35 m apart, approaching
  inwards, bars along x, the basket's stance (0.29 m); the height varies;
* ``front_grip_spread_m`` / ``side_grip_spread_m``: the same at the bundled heights
  (0.9 m / 1.05 m), the distance between the hands varies;
* ``reach_m``: the knob pose at 0.9 m, the distance ahead varies.

Two tests per candidate value. The IK: PlaCo's whole-body solver of the controller,
converged on the targets with the feet and the COM held; the value passes when the hand
ends within 1 cm and 0.1 rad of its target and the feet and COM within their
tolerances. The closed loop: the robot standing in MuJoCo moves its hands from the
standing pose to the targets along a 1.5 s minimum-jerk path and holds 1.5 s; the value
passes when nothing fails or falls, every hand's true grasp point ends within 1.5 cm of
its target and the measured ZMP stays inside the soles during the hold. The closed-loop
range lies inside the IK's; it is robot.yaml's ``limit`` (beyond it the robot cannot
hold its hand there). robot.yaml's ``supported`` is what the task runs showed
(docs/envelope.md).

Loads: ``push_force_per_hand_n`` and ``payload_kg`` walk 1 m with
:func:`csgc.benchkit.walk_scenario` (a constant force opposing the walk on each hand; a
box welded between the hands), seeds 0-2: the largest load without a fall (robot.yaml's
``limit``) and the largest with the measured ZMP inside the soles (margin >= 0).

Binary search from the bundled value outwards to a resolution of 5 mm (hands) or 1 N /
0.5 kg (loads; the searches stop at 80 N and 30 kg). Prints the ranges and robot.yaml's
limits; ``--json`` one JSON line per range.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
import time
import warnings
from dataclasses import dataclass
from typing import Callable

import numpy as np

HAND_POS_TOL_IK_M = 0.01
HAND_ROT_TOL_IK_RAD = 0.1
HAND_POS_TOL_LOOP_M = 0.015
MOVE_S = 1.5
HOLD_S = 1.5


def _T(R: np.ndarray, p) -> np.ndarray:
    T = np.eye(4)
    T[:3, :3] = R
    T[:3, 3] = p
    return T


def _axes(approach, bar) -> np.ndarray:
    x = np.asarray(approach, float)
    y = np.asarray(bar, float)
    return np.column_stack([x, y, np.cross(x, y)])


# ---------------------------------------------------------------- hand poses (walk frame)
def knob_pose(height_m: float, ahead_m: float | None = None) -> dict[str, np.ndarray]:
    """The right hand on a door knob at the door's stance (walk frame)."""
    from csgc.strategies.kinds.door import DoorBehaviour

    ahead = DoorBehaviour.reach_m if ahead_m is None else ahead_m
    return {"right_hand": _T(_axes([1, 0, 0], [0, 1, 0]), [ahead, -DoorBehaviour.lateral_m, height_m])}


def front_grips(height_m: float, spread_m: float = 0.30) -> dict[str, np.ndarray]:
    """Both hands on a horizontal bar ahead (a cart's handle) at its stance."""
    from csgc.strategies.kinds.base import ObjectBehaviour

    R = _axes([1, 0, 0], [0, 1, 0])
    a = ObjectBehaviour.reach_m
    return {"left_hand": _T(R, [a, spread_m / 2, height_m]),
            "right_hand": _T(R, [a, -spread_m / 2, height_m])}


def side_grips(height_m: float, spread_m: float = 0.35) -> dict[str, np.ndarray]:
    """Both hands on a basket's side bars (bars along x, approaching inwards)."""
    a = 0.4 / 2 + 0.09  # the bundled basket's stance: size_x / 2 + body clearance
    return {"left_hand": _T(_axes([0, -1, 0], [1, 0, 0]), [a, spread_m / 2, height_m]),
            "right_hand": _T(_axes([0, 1, 0], [-1, 0, 0]), [a, -spread_m / 2, height_m])}


@dataclass(frozen=True)
class HandRange:
    name: str
    nominal: float
    poses: Callable[[float], dict[str, np.ndarray]]
    span: tuple[float, float]  # search bounds (low, high)


HAND_RANGES = (
    HandRange("one_hand_height_m", 0.90, knob_pose, (0.3, 1.6)),
    HandRange("two_hand_height_m", 0.90, front_grips, (0.3, 1.6)),
    HandRange("side_grip_height_m", 1.05, side_grips, (0.3, 1.6)),
    HandRange("front_grip_spread_m", 0.30, lambda s: front_grips(0.90, s), (0.0, 1.2)),
    HandRange("side_grip_spread_m", 0.35, lambda s: side_grips(1.05, s), (0.1, 1.2)),
    HandRange("reach_m", 0.38, lambda a: knob_pose(0.90, a), (0.1, 1.0)),
)


# ---------------------------------------------------------------- the two tests
class Tester:
    """The IK test and the closed-loop test of a set of hand targets."""

    def __init__(self, desc):
        from csgc.runtime.closed_loop import ClosedLoop

        self.desc = desc
        self._make_loop = lambda: ClosedLoop(desc)  # the controller is reset standing

    def ik_ok(self, poses: dict[str, np.ndarray]) -> bool:
        """The controller's whole-body IK converges with every hand on its target."""
        from csgc.control.errors import WholeBodySolveError
        from csgc.control.controller import walk_frame

        loop = self._make_loop()
        ctl = loop.controller
        feet_T = {s: f.T_world_sole() for s, f in ctl.feet.items()}
        com = ctl.wb.com_world()
        tg = ctl._targets(feet_T=feet_T, com_xy=com[:2], disp={h: np.zeros(3) for h in ("left_hand", "right_hand")})
        W = walk_frame(feet_T["left"], feet_T["right"])
        for h, T in poses.items():
            setattr(tg, f"T_world_{h}", W @ T)
        try:
            ctl.wb.converge(tg, iterations=300)
        except WholeBodySolveError:
            return False
        for h, T in poses.items():
            got = ctl.wb.T_world(ctl.frames[h])
            want = W @ T
            if np.linalg.norm(got[:3, 3] - want[:3, 3]) > HAND_POS_TOL_IK_M:
                return False
            cos = (np.trace(got[:3, :3].T @ want[:3, :3]) - 1.0) / 2.0
            if math.acos(max(-1.0, min(1.0, cos))) > HAND_ROT_TOL_IK_RAD:
                return False
        return True

    def loop_ok(self, poses: dict[str, np.ndarray]) -> bool:
        """The standing robot moves its hands there and holds them (truth-based check)."""
        import mujoco

        from csgc.control.inputs import ControllerInputs, HandTarget

        loop = self._make_loop()
        ctl = loop.controller
        hand_body = {h: mujoco.mj_name2id(loop.model, mujoco.mjtObj.mjOBJ_BODY,
                                          loop.handles.name(getattr(self.desc.frames, h)))
                     for h in poses}
        start: dict = {}

        def on_tick(lp, t: float) -> None:
            if not start:
                start["t"] = t
                start["T"] = {h: ctl.default_hands[h].copy() for h in poses}
            s = min(1.0, (t - start["t"]) / MOVE_S)
            a = 10 * s**3 - 15 * s**4 + 6 * s**5
            targets = {}
            for h, T in poses.items():
                T0 = start["T"][h]
                Ti = T.copy()
                Ti[:3, 3] = (1 - a) * T0[:3, 3] + a * T[:3, 3]
                Ti[:3, :3] = _slerp(T0[:3, :3], T[:3, :3], a)
                targets[h] = HandTarget(Ti, "walk")
            lp.controller.set_inputs(ControllerInputs(hand_targets=targets))

        try:
            rec = loop.run(MOVE_S + HOLD_S, on_tick)
        except Exception:  # noqa: BLE001 - a controller failure fails the value
            return False
        hold = np.asarray(rec.zmp_margin[-int(HOLD_S / 0.002):])  # the hold, standing
        if rec.fell or not (hold.size and hold.min() >= 0.0):
            return False
        d = loop.data
        fb = loop._foot_body
        Tl, Tr = (_body_T(d, fb["left_foot"]), _body_T(d, fb["right_foot"]))
        from csgc.control.controller import walk_frame

        W = walk_frame(Tl, Tr)
        for h, T in poses.items():
            p = d.xpos[hand_body[h]]
            if np.linalg.norm(p - (W @ T)[:3, 3]) > HAND_POS_TOL_LOOP_M:
                return False
        return True


def _body_T(d, body: int) -> np.ndarray:
    return _T(d.xmat[body].reshape(3, 3), d.xpos[body])


def _slerp(R0: np.ndarray, R1: np.ndarray, a: float) -> np.ndarray:
    """Rotation a of the way from R0 to R1 (about their relative axis)."""
    Rrel = R0.T @ R1
    cos = max(-1.0, min(1.0, (np.trace(Rrel) - 1.0) / 2.0))
    ang = math.acos(cos)
    if ang < 1e-9:
        return R1.copy()
    axis = np.array([Rrel[2, 1] - Rrel[1, 2], Rrel[0, 2] - Rrel[2, 0], Rrel[1, 0] - Rrel[0, 1]])
    n = np.linalg.norm(axis)
    if n < 1e-9:  # 180 deg: any perpendicular axis
        w, v = np.linalg.eigh(Rrel + Rrel.T)
        axis = v[:, np.argmax(w)]
    else:
        axis = axis / n
    K = np.array([[0, -axis[2], axis[1]], [axis[2], 0, -axis[0]], [-axis[1], axis[0], 0]])
    th = a * ang
    return R0 @ (np.eye(3) + math.sin(th) * K + (1 - math.cos(th)) * K @ K)


def search(ok: Callable[[float], bool], inside: float, outside: float, resolution: float) -> float:
    """The last passing value between ``inside`` (passes) and ``outside`` (binary search;
    ``outside`` itself if it passes)."""
    if ok(outside):
        return outside
    while abs(outside - inside) > resolution:
        mid = 0.5 * (inside + outside)
        if ok(mid):
            inside = mid
        else:
            outside = mid
    return inside


def hand_range(tester: Tester, r: HandRange, resolution: float = 0.005) -> dict:
    """``limit`` from the IK, then ``supported`` from the closed loop inside it."""
    ik = lambda v: tester.ik_ok(r.poses(v))  # noqa: E731
    cl = lambda v: tester.loop_ok(r.poses(v))  # noqa: E731
    if not ik(r.nominal) or not cl(r.nominal):
        return {"name": r.name, "error": f"the bundled value {r.nominal} fails"}
    reach = (search(ik, r.nominal, r.span[0], resolution),
             search(ik, r.nominal, r.span[1], resolution))
    hold = (search(cl, r.nominal, reach[0], resolution), search(cl, r.nominal, reach[1], resolution))
    return {"name": r.name, "nominal": r.nominal, "ik": reach, "closed_loop": hold,
            "limit": hold}


def load_range(desc, name: str, hi: float, resolution: float, seeds=(0, 1, 2)) -> dict:
    """A walking load's range: ``limit`` without a fall, ``supported`` with margin >= 0."""
    from csgc.benchkit import walk_scenario

    def walk(v: float, seed: int) -> dict:
        push, payload = (v, 0.0) if name == "push_force_per_hand_n" else (0.0, v)
        return walk_scenario(desc, 1.0, push, payload, seed)[0]

    def no_fall(v: float) -> bool:
        return not any(walk(v, s)["fell"] for s in seeds)

    def inside(v: float) -> bool:
        runs = [walk(v, s) for s in seeds]
        return all(not m["fell"] and m["zmp_margin_min_m"] >= 0 for m in runs)
    lim = search(no_fall, 0.0, hi, resolution)
    zmp = search(inside, 0.0, lim, resolution)
    return {"name": name, "nominal": 0.0, "no_fall": (0.0, lim), "zmp_inside": (0.0, zmp),
            "limit": (0.0, lim)}


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--only", nargs="+", help="these ranges only")
    ap.add_argument("--robot", default="hrp2box")
    ap.add_argument("--json", action="store_true")
    args = ap.parse_args(argv)

    from csgc.robots import load_robot

    warnings.filterwarnings("ignore", message="Attaching a spec with an empty prefix")
    desc = load_robot(args.robot)
    want = set(args.only or [r.name for r in HAND_RANGES] + ["push_force_per_hand_n", "payload_kg"])
    tester = Tester(desc)
    results = []
    for r in HAND_RANGES:
        if r.name in want:
            t0 = time.perf_counter()
            results.append({**hand_range(tester, r), "wall_s": time.perf_counter() - t0})
            _show(results[-1], args.json)
    for name, hi, res in (("push_force_per_hand_n", 80.0, 1.0), ("payload_kg", 30.0, 0.5)):
        if name in want:
            t0 = time.perf_counter()
            results.append({**load_range(desc, name, hi, res), "wall_s": time.perf_counter() - t0})
            _show(results[-1], args.json)
    if not args.json:
        print("\nrobot.yaml envelope limits (supported: from the task runs, docs/envelope.md):")
        for r in results:
            if "error" not in r:
                lim = r["limit"]
                print(f"  {r['name']}: limit [{lim[0]:.3g}, {lim[1]:.3g}]")
    return 0


def _show(r: dict, as_json: bool) -> None:
    if as_json:
        print(json.dumps(r), flush=True)
    elif "error" in r:
        print(f"{r['name']:>22}: {r['error']}", flush=True)
    elif "ik" in r:
        (i0, i1), (c0, c1) = r["ik"], r["closed_loop"]
        print(f"{r['name']:>22}: bundled {r['nominal']:g}; IK [{i0:.3f}, {i1:.3f}]; "
              f"closed loop [{c0:.3f}, {c1:.3f}] ({r['wall_s']:.0f} s)", flush=True)
    else:
        print(f"{r['name']:>22}: no fall up to {r['no_fall'][1]:.3g}; ZMP inside the soles "
              f"up to {r['zmp_inside'][1]:.3g} ({r['wall_s']:.0f} s)", flush=True)


if __name__ == "__main__":
    sys.exit(main())

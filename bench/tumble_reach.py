"""Can hrp2box hold a box's bar through a tumble? The hands' targets along the tumble,
checked with the controller's whole-body IK from every stance clear of the box.

    python bench/tumble_reach.py                      # the box of issue 12 (0.4 x 0.4 x 0.6 m)
    python bench/tumble_reach.py --size 0.4,0.4,0.6 --bar-height 0.55 --json

The box (``csgc.spec.models.Box``, its frame at the footprint centre, the bar across its
-x face) is turned about its +x bottom edge, away from the robot, by each angle of
``--angles`` (deg; 90 = lying on its +x face). The two hands hold the bar where
``csgc.strategies.kinds.box.BoxBehaviour`` puts them, turned with the box (the grasp is
rigid); the hand may grip the bar at any pitch about the bar's axis (``--pitches``, deg,
positive = the approach pitched down), kept through the tumble. The robot stands facing
+x, its mid-feet pose at x (``--stances``, m, y = 0), and a stance counts only when it is
*clear*: the toes (half the sole length ahead of the mid-feet) at least ``--clearance``
behind every part of the box and its bar below 0.5 m (the legs).

For every angle the script prints the stances from which the IK holds both hands on the
bar (``bench/envelope.py``'s test: converged, hands within 1 cm and 0.1 rad, feet and COM
held; no collision test of arms or trunk with the box, so it is optimistic), for the best
pitch, and which of them are clear. A tumble is possible from one stance when a clear
stance reaches every angle, with stepping when every angle has some clear stance; an
angle without any clear stance cannot be held at all. ``--com-drop D`` asks the IK for
the COM ``D`` m below the standing height (a crouch; the controller itself keeps the COM
height fixed) and checks that it gets there within 1 cm. Robot: hrp2box. About 1 min.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(ROOT / "bench"))

LEG_HEIGHT_M = 0.5
"""Box points below this height (m) must stay clear of the feet."""


def _floats(text: str) -> list[float]:
    return [float(v) for v in text.split(",") if v.strip()]


def _rot_y(a: float) -> np.ndarray:
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]])


def _below(poly: np.ndarray, height: float) -> np.ndarray:
    """The part of the convex polygon ``poly`` ((n, 2) x, z) at or below ``height``."""
    out = []
    for a, b in zip(poly, np.roll(poly, -1, axis=0)):
        if a[1] <= height:
            out.append(a)
        if (a[1] - height) * (b[1] - height) < 0:
            out.append(a + (height - a[1]) / (b[1] - a[1]) * (b - a))
    return np.array(out)


def near_extent(size, bar_height: float, angle: float) -> float:
    """The smallest x (m, object frame standing) of the box and its bar below
    ``LEG_HEIGHT_M`` with the box turned ``angle`` (rad) about its +x bottom edge (the
    box's side section, a rectangle in x-z, clipped at that height)."""
    from csgc.strategies.kinds.box import BOX_BAR_STANDOFF_M

    d, h = float(size[0]), float(size[2])
    c, s_ = math.cos(angle), math.sin(angle)

    def turn(x: float, z: float) -> np.ndarray:  # about the edge (d/2, 0), top toward +x
        rx = x - d / 2
        return np.array([d / 2 + rx * c + z * s_, -rx * s_ + z * c])

    section = np.array([turn(-d / 2, 0.0), turn(d / 2, 0.0), turn(d / 2, h), turn(-d / 2, h)])
    low = _below(section, LEG_HEIGHT_M)
    xs = list(low[:, 0]) if len(low) else [float(section[:, 0].min())]
    bar = turn(-d / 2 - BOX_BAR_STANDOFF_M, bar_height)
    if bar[1] <= LEG_HEIGHT_M:
        xs.append(float(bar[0]))
    return float(min(xs))


def grips(model: dict, angle: float, pitch: float) -> dict[str, np.ndarray]:
    """Both hands on the bar (object frame of the box standing, 4x4) with the box turned
    ``angle`` (rad) about its +x edge and the hand pitched ``pitch`` (rad) about the bar."""
    from csgc.strategies.kinds.box import BoxBehaviour

    kind = BoxBehaviour()
    T = kind.tumbled(np.eye(4), model, angle)
    P = np.eye(4)
    P[:3, :3] = _rot_y(pitch)
    return {f"{side}_hand": T @ kind.T_object_grasp(model, side) @ P
            for side in ("left", "right")}


def ik_holds(tester, poses: dict[str, np.ndarray], com_drop_m: float) -> bool:
    """``bench/envelope.py``'s IK test of the hand targets ``poses`` (walk frame), with the
    COM target ``com_drop_m`` below the standing height (0: the test as it is there)."""
    if com_drop_m == 0.0:
        return tester.ik_ok(poses)
    from envelope import HAND_POS_TOL_IK_M, HAND_ROT_TOL_IK_RAD

    from csgc.control.controller import walk_frame
    from csgc.control.errors import WholeBodySolveError

    ctl = tester._make_loop().controller
    feet_T = {s: f.T_world_sole() for s, f in ctl.feet.items()}
    com = ctl.wb.com_world()
    tg = ctl._targets(feet_T=feet_T, com_xy=com[:2],
                      disp={h: np.zeros(3) for h in ("left_hand", "right_hand")})
    tg.com_world = tg.com_world - np.array([0.0, 0.0, com_drop_m])
    W = walk_frame(feet_T["left"], feet_T["right"])
    for h, T in poses.items():
        setattr(tg, f"T_world_{h}", W @ T)
    try:
        ctl.wb.converge(tg, iterations=400)
    except WholeBodySolveError:
        return False
    if abs(float(ctl.wb.com_world()[2] - tg.com_world[2])) > 0.01:
        return False
    for h, T in poses.items():
        got, want = ctl.wb.T_world(ctl.frames[h]), W @ T
        if np.linalg.norm(got[:3, 3] - want[:3, 3]) > HAND_POS_TOL_IK_M:
            return False
        cos = (np.trace(got[:3, :3].T @ want[:3, :3]) - 1.0) / 2.0
        if math.acos(max(-1.0, min(1.0, cos))) > HAND_ROT_TOL_IK_RAD:
            return False
    return True


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--size", default="0.4,0.4,0.6", help="depth,width,height (m)")
    ap.add_argument("--bar-height", type=float, default=0.55, help="bar height (m)")
    ap.add_argument("--angles", default="0,10,20,30,40,50,60,70,80,90", help="deg")
    ap.add_argument("--pitches", default="0,30,60", help="hand pitch about the bar (deg)")
    ap.add_argument("--stances", default="-0.9,0.6,0.1", help="first,last,step of mid-feet x (m)")
    ap.add_argument("--clearance", type=float, default=0.03, help="toes behind the box (m)")
    ap.add_argument("--com-drop", type=float, default=0.0, help="COM below standing (m)")
    ap.add_argument("--json", action="store_true")
    args = ap.parse_args(argv)

    import warnings

    warnings.filterwarnings("ignore")
    from envelope import Tester

    from csgc.robots import load_robot

    desc = load_robot("hrp2box")
    toe = desc.foot.length_m / 2
    tester = Tester(desc)
    size = _floats(args.size)
    model = {"size_m": size, "bar_height_m": args.bar_height}
    a0, a1, step = _floats(args.stances)
    stances = [round(float(x), 3) for x in np.arange(a0, a1 + 1e-9, step)]
    t0 = time.process_time()
    rows = []
    for deg in _floats(args.angles):
        angle = math.radians(deg)
        limit = near_extent(size, args.bar_height, angle) - args.clearance - toe
        best = None
        for pitch_deg in _floats(args.pitches):
            targets = grips(model, angle, math.radians(pitch_deg))
            ok = []
            for x in stances:
                shift = np.eye(4)
                shift[0, 3] = -x
                if ik_holds(tester, {h: shift @ T for h, T in targets.items()},
                            args.com_drop):
                    ok.append(x)
            clear = [x for x in ok if x <= limit]
            key = (len(clear), len(ok))
            if best is None or key > best[0]:
                best = (key, pitch_deg, ok, clear)
        bar = grips(model, angle, 0.0)["left_hand"][:3, 3]
        rows.append({"angle_deg": deg, "bar_x_m": round(float(bar[0]), 3),
                     "bar_z_m": round(float(bar[2]), 3), "clear_below_x_m": round(limit, 3),
                     "pitch_deg": best[1], "ik_stances_x_m": best[2],
                     "clear_stances_x_m": best[3]})
    cpu = time.process_time() - t0
    if args.json:
        print(json.dumps({"size_m": size, "bar_height_m": args.bar_height,
                          "com_drop_m": args.com_drop, "rows": rows, "cpu_s": round(cpu, 1)}))
        return 0
    print(f"box {size} m, bar at {args.bar_height} m; mid-feet x searched {stances[0]}..{stances[-1]} m"
          f"; COM {args.com_drop} m below standing")
    print(f"{'angle':>5} {'bar x':>6} {'bar z':>6} {'clear if x <=':>13} {'pitch':>5}  IK holds from x (clear ones *)")
    for r in rows:
        marks = " ".join(f"{x:+.1f}{'*' if x in r['clear_stances_x_m'] else ''}"
                         for x in r["ik_stances_x_m"]) or "none"
        print(f"{r['angle_deg']:5.0f} {r['bar_x_m']:6.3f} {r['bar_z_m']:6.3f} "
              f"{r['clear_below_x_m']:13.3f} {r['pitch_deg']:5.0f}  {marks}")
    held = [r["angle_deg"] for r in rows if r["clear_stances_x_m"]]
    print(f"angles some clear stance holds: {held or 'none'}; "
          f"none holds: {[r['angle_deg'] for r in rows if not r['clear_stances_x_m']] or 'none'}")
    print(f"cpu {cpu:.1f} s")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())

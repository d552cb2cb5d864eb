"""Walking among known objects: a shortest collision-free path for the mid-feet point,
turned into the walks the footstep planner executes.

Frames and units: the controller's world (odometry) frame, z up, metres and radians.
Poses are mid-feet poses ``(x, y, yaw)``. Nothing here reads the simulator: obstacles
come from the task file's robot-visible models at the robot's beliefs.

Obstacles (:class:`Obstacle`: a rectangle and the clearance the mid-feet point keeps
from it):

- every known object with a ``size_m``: its footprint (``size_m`` x/y about its frame
  origin at the belief), kept ``BODY_CLEARANCE_M`` away. The task's own object too: the
  stance next to it lies inside its zone, which the rule below allows at the walk's end,
  and the way there keeps clear of it (paper task 5, door to the stance behind the
  cart: without the cart the path passed 0.27 m from its corner);
- every door: its leaf (``width_m`` x ``thickness_m`` on the hinge, turned by the
  believed ``hinge_rad`` towards ``opens``), kept ``WALL_CLEARANCE_M`` away;
- the room's walls (``room:``: ``WALL_THICKNESS_M`` thick, centred on the rectangle's
  edges, ends closing the corners; none when the room is absent or has no height), with
  a doorway cut where a door stands in a wall (as :mod:`csgc.sim.objects.room` cuts it:
  the door's centre on the wall's centre line, its plane parallel to the wall), and
  every door's jambs, all kept ``WALL_CLEARANCE_M`` away.

Rule for a straight leg ``a -> b``: for every obstacle the mid-feet point stays at
least its clearance from its rectangle, except within ``APPROACH_M`` of an end, where it
may come as close as it is at that end (``d(a)`` or ``d(b)``); ``TOLERANCE_M`` of slack.
A walk that starts or ends inside an obstacle's inflated zone (a stance next to its own
table, a stand) may be that close there, no closer, and only while leaving or arriving.

Path (:func:`find_path`): the shortest path over a visibility graph whose nodes are
the start, the goal, the vertices of an octagon around every inflated rectangle
(``clearance + VIA_MARGIN_M`` out from each side and corner) and the points straight out
of the zones the start and the goal lie in, those outside every inflated zone; an edge is a straight leg that keeps the rule (distance from a
segment to a rectangle computed exactly). No path: :func:`closing_obstacles` names a
smallest set of obstacles that closes the way (removing it opens a path).

Walks (:func:`walk_targets`): the path's legs become mid-feet targets, each one
``walk_to`` of the footstep planner, which goes straight to its target turning at a
constant rate on the way. Headings are chosen to minimise the footstep count
(:func:`walk_steps`, the planner's own increments rule, plus ``WALK_OVERHEAD_STEPS`` per
walk): on a waypoint the heading is the start's, the goal's or a leg's direction of
travel; the robot turns in place only at points clear of every inflated zone (never at
a stance next to an object), and a leg shorter than ``SHORT_LEG_M`` keeps its heading
unless it ends at the goal (the robot does not turn while stepping round an object).
"""

from __future__ import annotations

import heapq
import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from csgc.control.smallmath import wrap_angle
from csgc.strategies.walk_obstacles import (  # noqa: F401  (also imported from here)
    _Arrays,
    _point_distances,
    _door_local,
    BODY_CLEARANCE_M,
    DOOR_FRAME_DEPTH_M,
    DOOR_GAP_M,
    DOOR_JAMB_M,
    door_jambs,
    door_leaf,
    footprint_distance,
    footprint_obstacle,
    named_obstacles,
    Obstacle,
    room_walls,
    WALL_CLEARANCE_M,
    WALL_THICKNESS_M,
    walls_in_odometry,
    world_obstacles,
)

ROBOT_HALF_WIDTH_M = 0.27
"""Half the robot's width with its arms hanging (m): 0.54 m across (see
:mod:`csgc.strategies.kinds.door`)."""
VIA_MARGIN_M = 0.05
"""Path vertices lie this much further out than the clearance (m)."""
TOLERANCE_M = 0.01
"""Slack on the distances (m): a leg that comes no closer than its ends is clear."""
APPROACH_M = 0.6
"""How far from a start or goal inside an inflated zone a leg may stay as close as it is
there (m); farther on it keeps the full clearance (no walk along an object at a stance's
distance: a straight walk 0.26 m beside the cart's deck knocked it)."""
SHORT_LEG_M = 0.8
"""A walk shorter than this (m) keeps its heading unless it ends at the goal."""
TURN_LEG_M = 1.0
"""A long leg may stop this far (m) from its ends to turn there (see :func:`walk_targets`)."""
WALK_OVERHEAD_STEPS = 2
"""Footsteps one walk costs beyond its own (a stop and a start) when headings are chosen."""


# ----------------------------------------------------------------- exact distances


def _segment_distances(p: np.ndarray, q: np.ndarray, A: _Arrays) -> np.ndarray:
    """Exact distances (N, M) from the segments p[i] -> q[i] (N, 2) to the rectangles:
    0 when a segment meets a rectangle, else the least of its ends' distances and the
    rectangle's corners' distances to it."""
    pu, pv = A.local(p)
    qu, qv = A.local(q)
    du, dv = qu - pu, qv - pv
    t0, t1 = np.zeros_like(pu), np.ones_like(pu)
    inside = np.ones(pu.shape, bool)
    with np.errstate(divide="ignore", invalid="ignore"):
        for pc, dc, h in ((pu, du, A.hu), (pv, dv, A.hv)):
            flat = np.abs(dc) < 1e-12
            ta, tb = (-h - pc) / dc, (h - pc) / dc
            lo, hi = np.minimum(ta, tb), np.maximum(ta, tb)
            t0 = np.where(flat, t0, np.maximum(t0, lo))
            t1 = np.where(flat, t1, np.minimum(t1, hi))
            inside &= ~flat | (np.abs(pc) <= h)
    meets = inside & (t0 <= t1)
    best = np.minimum(
        np.hypot(np.maximum(np.abs(pu) - A.hu, 0.0), np.maximum(np.abs(pv) - A.hv, 0.0)),
        np.hypot(np.maximum(np.abs(qu) - A.hu, 0.0), np.maximum(np.abs(qv) - A.hv, 0.0)))
    dd = du * du + dv * dv
    for su in (-1.0, 1.0):
        for sv in (-1.0, 1.0):
            cu, cv = su * A.hu - pu, sv * A.hv - pv
            with np.errstate(divide="ignore", invalid="ignore"):
                s = np.where(dd > 1e-18, np.clip((cu * du + cv * dv) / dd, 0.0, 1.0), 0.0)
            best = np.minimum(best, np.hypot(cu - s * du, cv - s * dv))
    return np.where(meets, 0.0, best)


def _legs_ok(p: np.ndarray, q: np.ndarray, dp: np.ndarray, dq: np.ndarray,
             A: _Arrays) -> np.ndarray:
    """Whether each leg p[i] -> q[i] (N, 2) keeps the rule against every obstacle (N,):
    within ``APPROACH_M`` of an end the leg may come as close as that end (``dp``, ``dq``:
    the ends' distances, (N, M)), elsewhere no closer than the clearance."""
    L = np.linalg.norm(q - p, axis=1)
    with np.errstate(divide="ignore", invalid="ignore"):
        u = np.where(L > 1e-12, 1.0, 0.0)[:, None] * (q - p) / np.maximum(L, 1e-12)[:, None]
    ok = np.ones(len(p), bool)
    s_a = np.minimum(APPROACH_M, L)            # [0, s_a]: near the start
    s_b = np.maximum(L - APPROACH_M, 0.0)      # [s_b, L]: near the goal
    pieces = [(np.zeros_like(L), np.minimum(s_a, s_b)), (np.minimum(s_a, s_b), np.maximum(s_a, s_b)),
              (np.maximum(s_a, s_b), L)]
    R = A.clearance[None, :]
    for s0, s1 in pieces:
        use = s1 - s0 > 1e-9
        if not np.any(use):
            continue
        near_a = (s1 <= s_a + 1e-9)[:, None]
        near_b = (s0 >= s_b - 1e-9)[:, None]
        limit = np.minimum(R, np.minimum(np.where(near_a, dp, np.inf), np.where(near_b, dq, np.inf)))
        limit = np.where((dp <= 0.0) | (dq <= 0.0), 0.0, limit)  # an end inside: any way out
        seg = _segment_distances(p + s0[:, None] * u, p + s1[:, None] * u, A)
        ok &= ~use | np.all(seg >= limit - TOLERANCE_M, axis=1)
    return ok


def legs_clear(points: Sequence[Sequence[float]], obstacles: Sequence[Obstacle]) -> bool:
    """Whether the polyline ``points`` (xy, world) keeps the rule on every straight leg."""
    pts = np.array([list(p)[:2] for p in points], float)
    if len(pts) < 2 or not obstacles:
        return True
    keep = np.r_[True, np.linalg.norm(np.diff(pts, axis=0), axis=1) > 1e-9]
    pts = pts[keep]
    if len(pts) < 2:
        return True
    A = _Arrays(obstacles)
    d = _point_distances(pts, A)
    return bool(np.all(_legs_ok(pts[:-1], pts[1:], d[:-1], d[1:], A)))


# ----------------------------------------------------------------- the path
def _octagon(o: Obstacle) -> np.ndarray:
    """Vertices (8, 2) of the octagon ``clearance + VIA_MARGIN_M`` out around ``o``."""
    r = o.clearance + VIA_MARGIN_M
    k = r * math.tan(math.pi / 8.0)
    loc = []
    for su in (-1.0, 1.0):
        for sv in (-1.0, 1.0):
            loc.append((su * (o.half_u + r), sv * (o.half_v + k)))
            loc.append((su * (o.half_u + k), sv * (o.half_v + r)))
    loc = np.array(loc)
    c, s = math.cos(o.yaw), math.sin(o.yaw)
    return np.c_[o.x + c * loc[:, 0] - s * loc[:, 1], o.y + s * loc[:, 0] + c * loc[:, 1]]


def _exits(xy: np.ndarray, A: _Arrays) -> np.ndarray:
    """Points (K, 2) straight out of every inflated zone ``xy`` lies in: moved away from
    the footprint's nearest point to ``clearance + VIA_MARGIN_M`` from it, or from inside
    a footprint out through its nearer side (a start or a goal inside a zone reaches
    free space within ``APPROACH_M``; one inside a footprint may leave it any way)."""
    u, v = A.local(xy[None, :])
    u, v = u[0], v[0]
    nu = np.sign(u) * np.maximum(np.abs(u) - A.hu, 0.0)
    nv = np.sign(v) * np.maximum(np.abs(v) - A.hv, 0.0)
    d = np.hypot(nu, nv)
    out = []
    for k in np.flatnonzero(d < A.clearance + VIA_MARGIN_M):
        r = A.clearance[k] + VIA_MARGIN_M
        if d[k] > 1e-9:
            du, dv = nu[k] * (r - d[k]) / d[k], nv[k] * (r - d[k]) / d[k]
        elif A.hu[k] - abs(u[k]) < A.hv[k] - abs(v[k]):  # inside: out through the nearer side
            du, dv = np.copysign(A.hu[k] - abs(u[k]) + r, u[k]), 0.0
        else:
            du, dv = 0.0, np.copysign(A.hv[k] - abs(v[k]) + r, v[k])
        out.append((xy[0] + A.c[k] * du - A.s[k] * dv, xy[1] + A.s[k] * du + A.c[k] * dv))
    return np.array(out, float).reshape(-1, 2)


def find_path(start: Sequence[float], goal: Sequence[float],
              obstacles: Sequence[Obstacle]) -> list[tuple[float, float]] | None:
    """The shortest polyline (xy points, start first, goal last; world, m) from ``start``
    to ``goal`` whose every leg keeps the rule, or None when there is none."""
    a = np.array(start[:2], float)
    b = np.array(goal[:2], float)
    if not obstacles:
        return [tuple(a), tuple(b)]
    A = _Arrays(obstacles)
    if legs_clear([a, b], obstacles):
        return [(float(a[0]), float(a[1])), (float(b[0]), float(b[1]))]
    verts = np.concatenate([_octagon(o) for o in obstacles] + [_exits(e, A) for e in (a, b)])
    dv = _point_distances(verts, A)
    verts = verts[np.all(dv >= A.clearance - 1e-9, axis=1)]
    nodes = np.concatenate([a[None], b[None], verts])
    d = _point_distances(nodes, A)
    n = len(nodes)
    # lazy A* over the visibility graph: an edge is checked when its node is expanded
    dist = np.full(n, np.inf)
    prev = np.full(n, -1)
    done = np.zeros(n, bool)
    dist[0] = 0.0
    heap = [(float(np.linalg.norm(b - a)), 0)]
    while heap:
        _, i = heapq.heappop(heap)
        if done[i]:
            continue
        done[i] = True
        if i == 1:
            break
        js = np.flatnonzero(~done)
        if len(js) == 0:
            continue
        p = np.repeat(nodes[i][None], len(js), axis=0)
        ok = _legs_ok(p, nodes[js], np.repeat(d[i][None, :], len(js), axis=0), d[js], A)
        for j in js[ok]:
            nd = dist[i] + float(np.linalg.norm(nodes[j] - nodes[i]))
            if nd < dist[j] - 1e-12:
                dist[j], prev[j] = nd, i
                heapq.heappush(heap, (nd + float(np.linalg.norm(b - nodes[j])), int(j)))
    if not done[1]:
        return None
    path, k = [], 1
    while k != -1:
        path.append((float(nodes[k][0]), float(nodes[k][1])))
        k = int(prev[k])
    return path[::-1]


WALLS = "walls"
"""The name :func:`closing_obstacles` gives the room's walls and the door frames."""


def _is_wall(o: Obstacle) -> bool:
    return o.name.startswith("wall_") or o.name.endswith(" frame")


def closing_obstacles(start: Sequence[float], goal: Sequence[float],
                      obstacles: Sequence[Obstacle]) -> list[str]:
    """Names of the obstacles that close the way ``start`` -> ``goal``, [] when a path
    exists: the objects (door leaves included) of a barrier that, with the walls and door
    frames, leaves no path and of which none can be left out (e.g. a shelf and a cart
    whose inflated zones overlap each other and the walls), found by leaving out one
    object after the other, the farthest from the straight line first; then ``WALLS``
    when the barrier needs the walls too (alone, the objects leave a way round them)."""
    if find_path(start, goal, obstacles) is not None:
        return []
    walls = [o for o in obstacles if _is_wall(o)]
    objects = [o for o in obstacles if not _is_wall(o)]
    a, b = np.array(start[:2], float), np.array(goal[:2], float)
    far = _segment_distances(a[None], b[None], _Arrays(objects))[0] if objects else []
    keep = list(range(len(objects)))
    for i in sorted(keep, key=lambda i: -far[i]):
        trial = [k for k in keep if k != i]
        if find_path(start, goal, walls + [objects[k] for k in trial]) is None:
            keep = trial  # the way stays shut without it: it is not part of the barrier
    names: list[str] = []
    for i in keep:
        if objects[i].name not in names:
            names.append(objects[i].name)
    if walls and (not keep or find_path(start, goal, [objects[k] for k in keep]) is not None):
        names.append(WALLS)
    return names


# ----------------------------------------------------------------- headings and walks
def walk_steps(start: Sequence[float], target: Sequence[float], limits: Any = None) -> int:
    """Footsteps the footstep planner (:func:`csgc.control.footsteps.plan_to_pose`) takes
    from mid-feet pose ``start`` to ``target`` (x, y, yaw): the least count ``n`` of equal
    increments within ``limits`` (a ``StepLimits``; default its defaults), plus the
    last step bringing the feet together; 0 when already there."""
    if limits is None:
        from csgc.control.footsteps import StepLimits

        limits = StepLimits()
    dx, dy = float(target[0]) - float(start[0]), float(target[1]) - float(start[1])
    dyaw = wrap_angle(float(target[2]) - float(start[2]))
    if math.hypot(dx, dy) < 1e-3 and abs(dyaw) < 1e-3:
        return 0
    n = max(1, math.ceil(abs(dyaw) / limits.yaw_rad - 1e-9),
            math.ceil(math.hypot(dx, dy) / max(limits.forward_m, limits.lateral_m,
                                               limits.backward_m) - 1e-9))
    while n < 400:
        yaw = float(start[2]) + dyaw * np.arange(n) / n
        c, s = np.cos(yaw), np.sin(yaw)
        fx, fy = (c * dx + s * dy) / n, (-s * dx + c * dy) / n
        if (np.all(fx <= limits.forward_m + 1e-9) and np.all(-fx <= limits.backward_m + 1e-9)
                and np.all(np.abs(fy) <= limits.lateral_m + 1e-9)
                and abs(dyaw / n) <= limits.yaw_rad + 1e-9):
            return n + 1
        n += 1
    return 401


def walk_targets(start: Sequence[float], goal: Sequence[float],
                 path: Sequence[Sequence[float]], obstacles: Sequence[Obstacle] = (),
                 limits: Any = None) -> list[tuple[float, float, float, int]]:
    """The walks that follow ``path`` (xy, from ``start``'s to ``goal``'s position) from
    pose ``start`` to pose ``goal``: mid-feet targets ``(x, y, yaw, leg_end)`` (world;
    ``leg_end`` the index in ``path`` of the point that ends the leg the target lies on),
    headings chosen as the module docstring says (fewest footsteps). A target at the
    previous one's position is a turn in place; the last target is ``goal``.

    A leg of at least ``2 * TURN_LEG_M`` may stop ``TURN_LEG_M`` after its start and
    before its end (where the two parts keep the rule): there the robot can turn to face
    its way and back to the stance's heading, where the stance itself is too near an
    object to turn on."""
    path_pts = [np.array(p[:2], float) for p in path]
    h0, hg = wrap_angle(float(start[2])), wrap_angle(float(goal[2]))
    if len(path_pts) < 2:
        return [(float(goal[0]), float(goal[1]), hg, len(path_pts) - 1)]
    pts, leg_end, optional = _stops(path_pts, obstacles)
    n = len(pts) - 1
    dirs = [math.atan2(*(path_pts[k + 1] - path_pts[k])[::-1]) for k in range(len(path_pts) - 1)]
    cands: list[float] = []
    for h in [h0, hg, *dirs]:
        if all(abs(wrap_angle(h - c)) > 1e-3 for c in cands):
            cands.append(wrap_angle(h))
    if obstacles:
        A = _Arrays(obstacles)
        clear = np.all(_point_distances(np.array(pts), A) >= A.clearance - TOLERANCE_M, axis=1)
    else:
        clear = np.ones(n + 1, bool)
    targets = _fewest_steps(pts, leg_end, optional, clear, cands, h0, hg, limits)
    # the goal exactly (its heading unwrapped as given)
    gx, gy = float(goal[0]), float(goal[1])
    if not targets:
        return [(gx, gy, float(goal[2]), len(path_pts) - 1)]
    targets[-1] = (gx, gy, float(goal[2]), len(path_pts) - 1)
    return targets


def _stops(path_pts: list[np.ndarray], obstacles: Sequence[Obstacle]) -> tuple[list, list, list]:
    """The stops of a walk along ``path_pts`` (xy, m): the path's points and, on legs of
    at least ``2 * TURN_LEG_M``, optional stops ``TURN_LEG_M`` after a leg's start and
    before its end (where both parts keep clear). Returns (points, the index of the
    path point ending each stop's leg, whether each stop is optional)."""
    pts, leg_end, optional = [path_pts[0]], [0], [False]
    for k in range(len(path_pts) - 1):
        a, b = path_pts[k], path_pts[k + 1]
        length = float(np.linalg.norm(b - a))
        if length >= 2.0 * TURN_LEG_M:
            for s in (TURN_LEG_M / length, 1.0 - TURN_LEG_M / length):
                m = a + s * (b - a)
                if legs_clear([a, m, b], obstacles):
                    pts.append(m), leg_end.append(k + 1), optional.append(True)
        pts.append(b), leg_end.append(k + 1), optional.append(False)
    return pts, leg_end, optional


def _fewest_steps(pts: list[np.ndarray], leg_end: list[int], optional: list[bool],
                  clear: np.ndarray, cands: list[float], h0: float, hg: float,
                  limits: Any) -> list[tuple[float, float, float, int]]:
    """Dijkstra over (stop, heading, leaving) for the walks with the fewest footsteps:
    from the first stop at heading ``h0`` (rad) to the last at ``hg``, turning in place
    only at stops that are ``clear``, each heading one of ``cands``. Returns the targets
    (x, y, yaw, leg_end) in order."""
    n = len(pts) - 1

    def reachable(i: int) -> list[int]:
        """Stops a straight walk from stop ``i`` may end at (past optional stops only)."""
        out = []
        for j in range(i + 1, n + 1):
            out.append(j)
            if not optional[j]:
                break
        return out

    # Dijkstra over (stop, heading, leaving): arriving, then (turning in place and) leaving
    def key(k: int, h: float, leaving: bool) -> tuple:
        return (k, round(h, 6), leaving)

    best = {key(0, h0, False): 0.0}
    back: dict = {}
    heap = [(0.0, 0, key(0, h0, False), h0)]
    tie, end = 1, None
    while heap:
        cost, _, node, h = heapq.heappop(heap)
        if cost > best.get(node, math.inf) + 1e-12:
            continue
        k, _, leaving = node
        if k == n and leaving:
            end = node
            break
        p = pts[k]
        moves = []
        if not leaving:
            outs = [hg] if k == n else cands
            for h2 in outs:
                if abs(wrap_angle(h2 - h)) <= 1e-3:
                    moves.append((key(k, h2, True), h2, 0.0, None))
                elif clear[k]:
                    c = walk_steps((p[0], p[1], h), (p[0], p[1], h2), limits) + WALK_OVERHEAD_STEPS
                    moves.append((key(k, h2, True), h2, c, (p[0], p[1], h2, leg_end[k])))
        else:
            for j in reachable(k):
                q = pts[j]
                short = float(np.linalg.norm(q - p)) < SHORT_LEG_M
                for h2 in cands:
                    if short and j < n and abs(wrap_angle(h2 - h)) > 1e-3:
                        continue  # no turning on a short leg round an object
                    c = walk_steps((p[0], p[1], h), (q[0], q[1], h2), limits) + WALK_OVERHEAD_STEPS
                    moves.append((key(j, h2, False), h2, c, (q[0], q[1], h2, leg_end[j])))
        for nxt, h2, c, target in moves:
            nc = cost + c
            if nc < best.get(nxt, math.inf) - 1e-12:
                best[nxt] = nc
                back[nxt] = (node, target)
                heapq.heappush(heap, (nc, tie, nxt, h2))
                tie += 1
    targets = []
    node = end
    while node in back:
        node, target = back[node]
        if target is not None:
            targets.append(target)
    return [(float(x), float(y), float(h), int(e)) for x, y, h, e in targets[::-1]]


@dataclass
class WalkPlan:
    """A planned walk from a mid-feet pose: ``path`` (xy, world, m; the start first, the
    goal last), the walks' mid-feet ``targets`` (x, y, yaw; world) with, per target, the
    index in ``path`` of the point ending the leg it lies on (``leg_ends``); or, when no
    path exists, ``blocked_by``: the names of the obstacles closing the way."""

    path: list[tuple[float, float]]
    targets: list[tuple[float, float, float]]
    leg_ends: list[int]
    blocked_by: list[str]

    @property
    def blocked(self) -> bool:
        return bool(self.blocked_by)

    @property
    def length_m(self) -> float:
        return float(sum(math.dist(p, q) for p, q in zip(self.path, self.path[1:])))

    def remaining(self, done: int, here: Sequence[float]) -> list[tuple[float, float]]:
        """The path still to walk (xy) once the first ``done`` targets are reached, from
        the mid-feet position ``here``: ``here``, then the path points still ahead."""
        end = self.leg_ends[done - 1] if done > 0 else 0
        ahead = list(self.path[end:])
        if done > 0 and math.dist(self.targets[done - 1][:2], self.path[end]) < 1e-6:
            ahead = ahead[1:]  # the target was that point: the robot stands on it
        return [(float(here[0]), float(here[1]))] + ahead


def plan_walk(start: Sequence[float], goal: Sequence[float], obstacles: Sequence[Obstacle],
              limits: Any = None) -> WalkPlan:
    """The walk from mid-feet pose ``start`` to ``goal`` (x, y, yaw; world): the shortest
    path keeping the rule and its walks, or the obstacles closing the way. ``limits``:
    the footstep planner's ``StepLimits`` (default its defaults)."""
    path = find_path(start, goal, obstacles)
    if path is None:
        names = closing_obstacles(start, goal, obstacles) or [o.name for o in obstacles]
        return WalkPlan([], [], [], names)
    walks = walk_targets(start, goal, path, obstacles, limits)
    return WalkPlan(path, [w[:3] for w in walks], [w[3] for w in walks], [])

"""Ground truth of the contacts between objects: which touched what, when, how hard.

An evaluation instrument, like :mod:`csgc.sim.truth`: the runtime reads it for the log
and the summary, the controller side never sees it. It answers the question a detector
alone cannot: when a push reports no unexpected contact, did the object touch nothing,
or did the detector miss it?

Every call of :meth:`ContactLedger.observe` scans MuJoCo's active contacts once and
keeps, per pair of *parts*, the intervals during which they touched. A part is
``"<object>/<body>"`` for a body of an object (``"door/door"`` is a door's leaf,
``"door/door/frame"`` its frame), or ``"world/<geom>"`` for static geometry that belongs
to no object (a room wall); the floor and the robot are left out (the floor carries
every object, the robot's hands hold them: neither is an unexpected contact). An
interval ends when the pair has not touched for ``gap_s``: a cart pushing a free door
leaf open knocks it in bursts of a few milliseconds, 0.5-1 s apart, as the leaf swings
away and the cart catches up (measured on the paper experiment: six knocks of 45-237 N
over 3.2 s), and that is one contact.

Units: s, N (the normal force is MuJoCo's constraint force of the contact, summed over
the pair's contact points).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Iterable, Mapping

import mujoco
import numpy as np


@dataclass
class ContactInterval:
    """One stretch of time two parts touched.

    Attributes:
        parts: the two parts, sorted (``"<object>/<body>"`` or ``"world/<geom>"``).
        t_start_s, t_end_s: first and last sim time they touched (s).
        peak_normal_n: largest summed normal force over the interval (N).
        impulse_ns: time integral of that force (N s), a measure of how much it did.
    """

    parts: tuple[str, str]
    t_start_s: float
    t_end_s: float
    peak_normal_n: float = 0.0
    impulse_ns: float = 0.0

    @property
    def objects(self) -> tuple[str, str]:
        """The two object names (``"world"`` for static geometry)."""
        return (self.parts[0].split("/", 1)[0], self.parts[1].split("/", 1)[0])

    def as_dict(self) -> dict:
        return {"parts": list(self.parts), "t_start_s": round(self.t_start_s, 4),
                "t_end_s": round(self.t_end_s, 4),
                "duration_s": round(self.t_end_s - self.t_start_s, 4),
                "peak_normal_n": round(self.peak_normal_n, 3),
                "impulse_ns": round(self.impulse_ns, 4)}


@dataclass
class ContactLedger:
    """Contact intervals between the parts of a model (see the module docstring).

    Args:
        model: the compiled model.
        object_bodies: object name -> the names of its bodies (``BuiltObject.bodies``).
        ignore_geoms: names of static geoms never counted (the floor).
        ignore_bodies: names of bodies never counted, with their subtrees' geoms not
            counted either (the robot's root body).
        gap_s: an interval ends after the pair has not touched for this long (s).
    """

    model: mujoco.MjModel
    object_bodies: Mapping[str, Iterable[str]]
    ignore_geoms: Iterable[str] = ("floor",)
    ignore_bodies: Iterable[str] = ()
    gap_s: float = 1.0
    intervals: list[ContactInterval] = field(default_factory=list)
    _open: dict[tuple[str, str], ContactInterval] = field(default_factory=dict, repr=False)
    _t_last: float | None = field(default=None, repr=False)

    def __post_init__(self) -> None:
        m = self.model
        part_of_body: dict[int, str] = {}
        for obj, bodies in self.object_bodies.items():
            for b in bodies:
                bid = m.body(b).id
                part_of_body[bid] = f"{obj}/{b}"
        ignored_bodies = {m.body(b).id for b in self.ignore_bodies}
        ignored_geoms = {m.geom(g).id for g in self.ignore_geoms if _has_geom(m, g)}
        # each geom's part: its own body's, or its nearest object ancestor's
        self._part = np.full(m.ngeom, -1, dtype=np.int64)
        self._names: list[str] = []
        index: dict[str, int] = {}
        for g in range(m.ngeom):
            if g in ignored_geoms:
                continue
            b = int(m.geom_bodyid[g])
            part = None
            while True:
                if b in ignored_bodies:
                    part = None
                    break
                if b in part_of_body:
                    part = part_of_body[b]
                    break
                if b == 0:
                    part = f"world/{mujoco.mj_id2name(m, mujoco.mjtObj.mjOBJ_GEOM, g) or g}"
                    break
                b = int(m.body_parentid[b])
            if part is None:
                continue
            if part not in index:
                index[part] = len(self._names)
                self._names.append(part)
            self._part[g] = index[part]
        self._force = np.zeros(6)

    def observe(self, data: mujoco.MjData) -> None:
        """Scan the active contacts of ``data`` at its current time."""
        t = float(data.time)
        dt = 0.0 if self._t_last is None else max(0.0, t - self._t_last)
        self._t_last = t
        touching: dict[tuple[str, str], float] = {}
        n = int(data.ncon)
        if n:
            g1 = self._part[data.contact.geom1[:n]]
            g2 = self._part[data.contact.geom2[:n]]
            for i in np.flatnonzero((g1 >= 0) & (g2 >= 0) & (g1 != g2)):
                a, b = self._names[g1[i]], self._names[g2[i]]
                if a.startswith("world/") and b.startswith("world/"):
                    continue
                if a.split("/", 1)[0] == b.split("/", 1)[0]:
                    continue  # two parts of one object (a door's leaf on its frame)
                mujoco.mj_contactForce(self.model, data, int(i), self._force)
                key = (a, b) if a < b else (b, a)
                touching[key] = touching.get(key, 0.0) + abs(float(self._force[0]))
        for key, fn in touching.items():
            iv = self._open.get(key)
            if iv is None:
                iv = ContactInterval(key, t, t)
                self._open[key] = iv
                self.intervals.append(iv)
            iv.t_end_s = t
            iv.peak_normal_n = max(iv.peak_normal_n, fn)
            iv.impulse_ns += fn * dt
        for key in [k for k, iv in self._open.items()
                    if k not in touching and t - iv.t_end_s > self.gap_s]:
            del self._open[key]

    def involving(self, obj: str, since_s: float = float("-inf"),
                  until_s: float = float("inf")) -> list[ContactInterval]:
        """The intervals of object ``obj`` with anything that started in
        ``[since_s, until_s]`` (s)."""
        return [iv for iv in self.intervals
                if obj in iv.objects and since_s <= iv.t_start_s <= until_s]


def _has_geom(model: mujoco.MjModel, name: str) -> bool:
    return mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_GEOM, name) >= 0

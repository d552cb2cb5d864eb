"""The record of a task's grasp attempts, and what it says when they keep failing.

Every grasp (:class:`csgc.strategies.grasp.Grasp`) appends one :class:`GraspAttempt` to
the task's memory (``ctx.memory.grasp_attempts``): where the robot believed the object
and its handles were, what each touch search found, how far each hand was from its grasp
frame when the fingers closed, and how the grasp was classified. When the recovery arcs
run out, :func:`not_found_explanation` turns a run of grasps whose fingers closed on air
(``fail1``, the hand holding nothing) into the task's failure reason: the object was not
found where believed, with that evidence, rather than "retry budget exhausted".

Frames and units: the controller's world (odometry) frame; m, deg in the text.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

CLOSED_ON_AIR = "fail1"
"""The grasp-state label of a hand whose fingers closed on nothing (robot.yaml)."""
MIN_ATTEMPTS = 2
"""Fewer grasps closing on air than this is bad luck (an early close), not a missing object."""
SHORT_OF_GRASP_M = 0.03
"""Hands that closed this far (m) or farther from their grasp frames in every attempt did
not get to where the handle was believed: the explanation says so."""


@dataclass
class Search:
    """One touch search of a grasp: which, how far the hands went, where each touched.

    Attributes:
        name: ``approach`` (on along the approach axis past the grasp frame),
            ``along-bars`` or ``across-bars`` (:mod:`csgc.strategies.grasp`).
        searched_m: the longest slide (m).
        touched_m: hand -> distance slid at its touch (m); a hand absent touched nothing.
    """

    name: str
    searched_m: float
    touched_m: dict[str, float] = field(default_factory=dict)

    def describe(self) -> str:
        if not self.touched_m:
            return f"the {self.name} search touched nothing over {100 * self.searched_m:.0f} cm"
        if self.name == "approach":  # distances from the grasp point along the approach
            where = ", ".join(
                f"{_hand(h)} {100 * abs(d):.1f} cm {'before' if d < 0 else 'past'} its grasp point"
                for h, d in self.touched_m.items())
        else:
            where = ", ".join(f"{_hand(h)} after {100 * d:.1f} cm"
                              for h, d in self.touched_m.items())
        return f"the {self.name} search touched something with the {where}"


@dataclass
class GraspAttempt:
    """One grasp of the task.

    Attributes:
        t: sim time the grasp was classified, after the fingers closed (s).
        believed: the object's believed pose at the grasp's start: [x (m), y (m), yaw (rad)].
        handles_m: hand -> believed grasp point (3,) at the grasp's start (m, world).
        searches: the touch searches made, in order.
        hand_error_m: hand -> distance of the measured hand from its grasp frame when the
            fingers closed (m).
        labels: hand -> grasp state (``success``, ``fail1``, ``fail2``).
    """

    t: float
    believed: list[float]
    handles_m: dict[str, list[float]]
    searches: list[Search] = field(default_factory=list)
    hand_error_m: dict[str, float] = field(default_factory=dict)
    labels: dict[str, str] = field(default_factory=dict)

    @property
    def closed_on_air(self) -> bool:
        return any(lab == CLOSED_ON_AIR for lab in self.labels.values())

    @property
    def touched(self) -> bool:
        return any(s.touched_m for s in self.searches)

    def describe(self) -> str:
        parts = [", ".join(f"{_hand(h)} {lab}" + (" (closed on air)" if lab == CLOSED_ON_AIR
                                                     else "")
                           for h, lab in self.labels.items())]
        parts += [s.describe() for s in self.searches]
        if self.hand_error_m:
            parts.append("hands closed " + ", ".join(
                f"{100 * e:.1f} cm" for e in self.hand_error_m.values()) + " from the grasp frames")
        return "; ".join(parts)


def attempts(memory: Any) -> list[GraspAttempt]:
    """The task's grasp attempts so far (oldest first), from its
    :class:`~csgc.strategies.context.TaskMemory`."""
    return memory.grasp_attempts


def not_found_explanation(memory: Any, object_name: str) -> str | None:
    """The failure reason when the last grasps (at least :data:`MIN_ATTEMPTS`, none since
    a success or a grasp that held something) all closed on air: the handle was not
    between the fingers where the belief put it. The evidence: the believed pose and
    grasp points, and per grasp what each touch search found (a touch that did not end
    on the handle is something else: a door's leaf, a panel) and how far the hands
    closed from their grasp frames. None otherwise."""
    run: list[GraspAttempt] = []
    for a in reversed(attempts(memory)):
        if not a.closed_on_air:
            break
        run.append(a)
    run.reverse()
    if len(run) < MIN_ATTEMPTS:
        return None
    first = run[0]
    x, y, yaw = first.believed
    handles = "; ".join(f"{_hand(h)} grasp point ({', '.join(f'{v:.2f}' for v in p)}) m"
                        for h, p in first.handles_m.items())
    tries = " | ".join(f"grasp {k + 1} at t={a.t:.1f} s: {a.describe()}"
                       for k, a in enumerate(run))
    found = ("no touch search found it" if not any(a.touched for a in run)
             else "the touch searches did not find the handle")
    short = ""
    if all(a.hand_error_m and min(a.hand_error_m.values()) >= SHORT_OF_GRASP_M for a in run):
        short = ("; the hands stopped short of the believed grasp points every time (out of "
                 "reach, or blocked by what they touched)")
    return (f"object not found where believed: '{object_name}' believed at x={x:.2f} m, "
            f"y={y:.2f} m, yaw={math.degrees(yaw):.1f} deg ({handles}); {len(run)} grasps "
            f"closed on air and {found}{short}: {tries}")


def _hand(hand: str) -> str:
    return hand.replace("_", " ")

"""Outcome labels: what a phase's Transition Condition returns, and what selects an arc.

Each arc of a Contact States Graph carries exactly one outcome label; a phase has at
most one out-arc per label, so the label a Transition Condition returns on a tick picks
the next phase without ambiguity (or returns nothing and the phase continues).

The labels, grouped by the heuristic of Fig. 3 that creates their arcs:

Chain arcs (Fig. 3 (1), generation from a primitive)
    ``begin``      start -> the first primitive's ``sep1-manip``.
    ``done``       a steady phase's Objective Motion converged -> the next transition;
                   a transition between two OE contact states finished (e.g.
                   ``dbl-f1->dbl-p1``); and ``sep2-manip`` -> ``final``.
    ``contact``    ``sep->dbl-f``: the grasp succeeded (hand joint angles nearest the
                   "success" reference posture) or the OR contact force was detected.
    ``rising``     ``dbl-f->co``: the object left the environment (saturation of the
                   estimated OE reaction force) -> ``co-manip``.
    ``landing``    ``co->dbl-f``: the object touched the environment again ->
                   ``dbl-f-manip``.
    ``released``   ``dbl-f->sep``: every hand let go -> ``sep-manip``.

Recovery arcs (Fig. 3 (2), releasing and reaching heuristic)
    ``grasp-failed``  the ``sep1->dbl-f`` transition found the grasp failed -> the
                      primitive's release phase.
    ``contact-lost``  a steady phase whose OR contact should be all-on observed OR
                      some-off (the ``err`` state) -> the primitive's release phase.
    ``retry``         ``sep2-manip`` after an error -> ``sep1-manip`` of the same
                      primitive (re-reach, re-grasp).

Multi-primitive arcs (Fig. 3 (3))
    ``tumbling``   detector on push-pull's ``dbl-f-manip``: the object inclines, pushing
                   cannot continue -> the release phase, after which ``sep2-manip``
                   takes ``switch``.
    ``joint-overload``  detector on push-pull's ``dbl-f-manip``: an arm joint's torque
                   stays near its limit -> the release phase, then ``switch`` (to a
                   more powerful primitive, e.g. two arms instead of one).
    ``switch``     ``sep2-manip`` -> ``sep1-manip`` of the next primitive by priority.

Loops (Sec. VI-A)
    ``not-converged``  pivot: ``dbl-f2-manip`` has not reached the objective pose ->
                       back to ``dbl-f1->dbl-p1`` for one more pivoting step.
"""

from __future__ import annotations

import re

BEGIN = "begin"
DONE = "done"
CONTACT = "contact"
RISING = "rising"
LANDING = "landing"
RELEASED = "released"
GRASP_FAILED = "grasp-failed"
CONTACT_LOST = "contact-lost"
TUMBLING = "tumbling"
JOINT_OVERLOAD = "joint-overload"
RETRY = "retry"
SWITCH = "switch"
NOT_CONVERGED = "not-converged"

#: Every outcome label csgc defines, with a one-line meaning (used in docs and the CLI).
OUTCOMES: dict[str, str] = {
    BEGIN: "start the task: go to the first primitive's reaching phase",
    DONE: "the phase finished normally (objective converged / OE transition finished)",
    CONTACT: "OR contact established: grasp succeeded or contact force detected",
    RISING: "the object left the environment (OE reaction force saturated)",
    LANDING: "the object touched the environment again",
    RELEASED: "every hand let go of the object",
    GRASP_FAILED: "the grasp failed while establishing OR contact",
    CONTACT_LOST: "OR contact some-off (err state) during an all-on phase",
    TUMBLING: "the object started to tumble while being pushed",
    JOINT_OVERLOAD: "an arm joint's torque stayed near its limit while pushing",
    RETRY: "after releasing on an error, reach and grasp again with the same primitive",
    SWITCH: "after releasing, continue with the next primitive by priority",
    NOT_CONVERGED: "pivot: objective pose not reached yet, do one more pivoting step",
}

#: Labels whose meaning the generator fixes; primitive files may not reuse them for
#: their own detectors or loops.
RESERVED: frozenset[str] = frozenset(
    {BEGIN, DONE, CONTACT, RISING, LANDING, RELEASED, GRASP_FAILED, CONTACT_LOST, RETRY, SWITCH}
)

_LABEL_RE = re.compile(r"^[a-z][a-z0-9]*(-[a-z0-9]+)*$")


def is_valid_label(label: str) -> bool:
    """True for a lowercase dash-separated label such as ``not-converged``."""
    return isinstance(label, str) and _LABEL_RE.match(label) is not None

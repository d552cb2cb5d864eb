"""Generate a task's Contact States Graph from its primitive requests (Fig. 3).

:func:`build_csg` applies the three heuristics of Sec. III-C plus the loops primitive
files declare:

(1) **Generation from a primitive.** Each primitive's indexed states become the phase
    chain ``sep1-manip -> sep1->X -> X-manip -> ... -> sep2-manip``. ``start`` leads to
    the first primitive's ``sep1-manip`` on ``begin``; the arc out of a steady phase is
    ``done`` (Objective Motion converged); the arc out of a transition names the contact
    change it waits for: ``contact`` (OR all-off -> all-on: grasp success / contact
    force), ``released`` (all-on -> all-off), ``rising`` (OE face -> none, into ``co``),
    ``landing`` (out of ``co``), ``done`` (between two OE contacts, e.g.
    ``dbl-f1->dbl-p1``). Every primitive's ``sep2-manip`` has ``done`` to ``final``.

(2) **Recovery (releasing and reaching).** Which phases detect which errors, and why:

    * ``grasp-failed`` on the primitive's first transition ``sep1->X``: that is where
      the hand closes (or presses) and the grasp is classified by the nearest reference
      hand posture (Fig. 9 (gamma)/(delta)) or by the OR contact force. No other phase
      establishes OR contact, so no other phase can see a failed grasp.
    * ``contact-lost`` on every phase whose planned OR contact is all-on throughout:
      the steady ``dbl-f``, ``dbl-l``, ``dbl-p`` and ``co`` phases, and the transitions
      between two such states (``dbl-f1->co`` rising, ``co->dbl-f2`` landing,
      ``dbl-f1->dbl-p1``...): the hands hold the object all along, so observing
      some-off means the object is in the ``err`` state of Fig. 2. ``err`` is never a
      planned phase; it is this outcome. (A rise takes seconds of growing lifting
      force: a grip that slips meanwhile must not wait for a rise that never comes.)
      ``sep`` phases have OR all-off and cannot lose a contact; a transition that
      makes or breaks the OR contact (``sep1->X``, ``X->sep2``) watches that change
      itself (``grasp-failed`` is the first one's error).
    * detectors declared with ``recovery: retry`` in the primitive file.

    Each of these arcs goes to the primitive's release phase (its last transition, into
    ``sep2``: ``dbl-f->sep2`` for push-pull, ``dbl-f2->sep2`` otherwise), and
    ``sep2-manip`` gets ``retry`` back to the same primitive's ``sep1-manip``
    (re-reach, re-grasp). Turned off with ``recovery=False`` (Fig. 3 (1) alone).

(3) **Multi-primitive switching.** Requests are ordered by priority (lower number
    first, ties in list order). ``sep2-manip`` of primitive k gets ``switch`` to
    ``sep1-manip`` of primitive k+1. Detectors declared with ``recovery: switch``
    (push-pull's ``tumbling`` on ``dbl-f-manip``: the shelf inclination estimated from
    the hands' orientations, Sec. VI-A) get an arc to the release phase, after which
    ``sep2-manip`` takes ``switch``. Re-trying cannot stop an object that tumbles
    (Sec. V-C (c)), so such detectors are wired only when a next primitive exists.

**Loops** from the primitive file, e.g. pivot: ``dbl-f2-manip`` returns to
``dbl-f1->dbl-p1`` on ``not-converged`` until the objective pose is reached.

The executor remembers why it entered the release phase: after an error ``sep2-manip``
answers ``retry`` (or ``switch`` after a switch detector), after normal completion
``done``. Each phase has at most one out-arc per outcome, so a returned label selects
exactly one arc.
"""

from __future__ import annotations

from collections import Counter
from dataclasses import dataclass
from typing import Literal, Sequence

import networkx as nx

from csgc.graph import outcomes
from csgc.graph.contact_states import ContactState, ORContact, StateLabel
from csgc.graph.phases import (
    FINAL,
    START,
    ChainPhase,
    Phase,
    group_name,
    qualified_name,
)
from csgc.graph.primitives import ARMS, PrimitiveDef, PrimitiveLibrary

HANDS: tuple[str, ...] = ("left", "right")

#: Edge attribute ``heuristic``: which rule of Fig. 3 created the arc.
CHAIN = "primitive"
RECOVERY = "recovery"
MULTI_PRIMITIVE = "multi-primitive"
LOOP = "loop"


@dataclass(frozen=True)
class PrimitiveRequest:
    """One primitive a task allows: its type, arm count, hand and priority.

    ``priority``: lower number = higher priority = tried first.
    ``hand``: only for single-arm requests; ``None`` lets the runtime choose.
    """

    type: str
    arms: Literal["single", "dual"]
    hand: Literal["left", "right"] | None = None
    priority: int = 1

    def __post_init__(self) -> None:
        if not isinstance(self.type, str) or not self.type:
            raise ValueError(f"primitive type must be a non-empty string, got {self.type!r}")
        if self.arms not in ARMS:
            raise ValueError(f"arms must be one of {', '.join(ARMS)}, got {self.arms!r}")
        if self.hand is not None and self.hand not in HANDS:
            raise ValueError(f"hand must be one of {', '.join(HANDS)} or None, got {self.hand!r}")
        if self.hand is not None and self.arms != "single":
            raise ValueError(f"hand {self.hand!r} given for a dual-arm {self.type!r} request")
        if isinstance(self.priority, bool) or not isinstance(self.priority, int):
            raise ValueError(f"priority must be an integer, got {self.priority!r}")


class GraphBuildError(ValueError):
    """The requests cannot form a graph (unsupported arms, duplicate outcome arcs)."""


def build_csg(
    task_name: str,
    requests: Sequence[PrimitiveRequest],
    library: PrimitiveLibrary,
    *,
    recovery: bool = True,
) -> nx.MultiDiGraph:
    """Build the Contact States Graph of one task.

    Args:
        task_name: stored as the graph attribute ``task``.
        requests: the task's primitives; ordered here by ``(priority, list position)``.
        library: where primitive types are looked up (``UnknownPrimitiveError`` if absent).
        recovery: apply heuristic (2); ``False`` reproduces Fig. 3 (1) alone.

    Returns:
        A MultiDiGraph whose nodes are phase names with the :class:`Phase` fields as
        attributes, and whose arcs carry ``outcome`` (also the edge key) and
        ``heuristic`` (``primitive``, ``recovery``, ``multi-primitive`` or ``loop``).
    """
    if not requests:
        raise GraphBuildError(f"task {task_name!r} lists no primitive")
    ordered = [r for _, r in sorted(enumerate(requests), key=lambda ir: (ir[1].priority, ir[0]))]
    primitives = [library.get(r.type) for r in ordered]
    for request, primitive in zip(ordered, primitives):
        if request.arms not in primitive.arms:
            raise GraphBuildError(
                f"primitive {primitive.name!r} cannot be used {request.arms}-arm; "
                f"it supports: {', '.join(sorted(primitive.arms))}"
            )

    g = nx.MultiDiGraph(task=task_name)
    _add_phase(g, Phase(name=START, kind="start", key=START))
    prefixed = len(ordered) > 1
    occurrences: Counter[tuple[str, str]] = Counter()
    placed: list[_PlacedPrimitive] = []
    for index, (request, primitive) in enumerate(zip(ordered, primitives)):
        occurrences[(request.arms, request.type)] += 1
        group = group_name(request.arms, request.type, occurrences[(request.arms, request.type)])
        placed.append(_place_chain(g, request, primitive, index, group if prefixed else None))
    _add_phase(g, Phase(name=FINAL, kind="final", key=FINAL))

    _add_arc(g, START, placed[0].reach, outcomes.BEGIN, CHAIN)
    for k, p in enumerate(placed):
        _add_arc(g, p.sep2, FINAL, outcomes.DONE, CHAIN)
        if recovery:
            _add_recovery_arcs(g, p)
        if k + 1 < len(placed):
            _add_switch_arcs(g, p, placed[k + 1])
    return g


@dataclass(frozen=True)
class _PlacedPrimitive:
    """A primitive's chain once placed in the graph (qualified names)."""

    primitive: PrimitiveDef
    names: dict[str, str]  # local phase name -> graph phase name
    chain: tuple[ChainPhase, ...]

    @property
    def reach(self) -> str:
        return self.names[self.chain[0].name]

    @property
    def sep2(self) -> str:
        return self.names[self.chain[-1].name]

    @property
    def release(self) -> str:
        return self.names[self.chain[-2].name]


def _place_chain(
    g: nx.MultiDiGraph,
    request: PrimitiveRequest,
    primitive: PrimitiveDef,
    index: int,
    group: str | None,
) -> _PlacedPrimitive:
    chain = tuple(primitive.chain())
    names = {c.name: qualified_name(group, c.name) for c in chain}
    last = len(chain) - 1
    for i, c in enumerate(chain):
        role = "reach" if i == 0 else "release" if i == last else None
        _add_phase(
            g,
            Phase(
                name=names[c.name],
                kind=c.kind,
                states=c.states,
                key=c.key,
                role=role,
                primitive=primitive.name,
                primitive_index=index,
                arms=request.arms,
                hand=request.hand,
            ),
        )
    for a, b in zip(chain, chain[1:]):
        outcome = outcomes.DONE if a.kind == "steady" else _transition_outcome(*a.labels)
        _add_arc(g, names[a.name], names[b.name], outcome, CHAIN)
    for loop in primitive.loops:
        _add_arc(g, names[loop.source], names[loop.target], loop.outcome, LOOP)
    return _PlacedPrimitive(primitive=primitive, names=names, chain=chain)


def _transition_outcome(source: StateLabel, target: StateLabel) -> str:
    """The outcome that ends the transition phase ``source->target``."""
    before, after = source.state, target.state
    if before.or_contact is ORContact.ALL_OFF and after.or_contact is ORContact.ALL_ON:
        return outcomes.CONTACT
    if before.or_contact is ORContact.ALL_ON and after.or_contact is ORContact.ALL_OFF:
        return outcomes.RELEASED
    if after is ContactState.CO:
        return outcomes.RISING
    if before is ContactState.CO:
        return outcomes.LANDING
    return outcomes.DONE


def _add_recovery_arcs(g: nx.MultiDiGraph, p: _PlacedPrimitive) -> None:
    _add_arc(g, p.names[p.chain[1].name], p.release, outcomes.GRASP_FAILED, RECOVERY)
    for c in p.chain:
        if all(label.state.or_contact is ORContact.ALL_ON for label in c.labels) \
                and p.names[c.name] != p.release:
            _add_arc(g, p.names[c.name], p.release, outcomes.CONTACT_LOST, RECOVERY)
    for detector in p.primitive.detectors:
        if detector.recovery == "retry":
            _add_arc(g, p.names[detector.phase], p.release, detector.outcome, RECOVERY)
    _add_arc(g, p.sep2, p.reach, outcomes.RETRY, RECOVERY)


def _add_switch_arcs(g: nx.MultiDiGraph, p: _PlacedPrimitive, following: _PlacedPrimitive) -> None:
    for detector in p.primitive.detectors:
        if detector.recovery == "switch":
            _add_arc(g, p.names[detector.phase], p.release, detector.outcome, MULTI_PRIMITIVE)
    _add_arc(g, p.sep2, following.reach, outcomes.SWITCH, MULTI_PRIMITIVE)


def _add_phase(g: nx.MultiDiGraph, phase: Phase) -> None:
    if phase.name in g:
        raise GraphBuildError(f"phase name {phase.name!r} occurs twice")
    attributes = phase.attributes()
    del attributes["name"]
    g.add_node(phase.name, **attributes)


def _add_arc(g: nx.MultiDiGraph, source: str, target: str, outcome: str, heuristic: str) -> None:
    for other, keyed in g.succ[source].items():
        if outcome in keyed:  # edge keys are the outcomes
            raise GraphBuildError(
                f"phase {source!r} would have two {outcome!r} arcs (to {other!r} and {target!r})"
            )
    g.add_edge(source, target, key=outcome, outcome=outcome, heuristic=heuristic)


def phase_of(g: nx.MultiDiGraph, name: str) -> Phase:
    """The :class:`Phase` record of node ``name``."""
    return Phase.from_attributes({"name": name, **g.nodes[name]})

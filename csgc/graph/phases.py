"""Phases: the nodes of a Contact States Graph, and how they are named.

A phase is either *steady* (the contact state does not change; named ``X-manip``) or a
*transition* (the contact state changes from X to Y; named ``X->Y``), plus the two
bookkeeping phases ``start`` and ``final`` (Sec. V-A).

A primitive's indexed state sequence ``sep1, dbl-f1, co, dbl-f2, sep2`` expands to the
chain ``sep1-manip, sep1->dbl-f1, dbl-f1-manip, dbl-f1->co, co-manip, co->dbl-f2,
dbl-f2-manip, dbl-f2->sep2, sep2-manip`` (:func:`chain_phases`).

Names inside a graph: with one primitive in a task the bare names above are used
(``sep1->dbl-f``), as in the paper's figures. With several primitives each phase is
prefixed with its group ``<arms>-<type>`` (``dual-pivot/dbl-f1->dbl-p1``); a second
request with the same arms and type gets ``#2`` (``dual-push-pull#2/sep1-manip``).

Every phase also has a ``key``: its name with indices removed (``dbl-f1->dbl-p1`` ->
``dbl-f->dbl-p``). Strategies are bound by key, since the paper uses "the same
Manipulation Strategy if the phase is the same".
"""

from __future__ import annotations

from dataclasses import dataclass, fields
from functools import lru_cache
from typing import Any, Literal, Sequence

from csgc.graph.contact_states import StateLabel, parse_state_label

PhaseKind = Literal["start", "final", "steady", "transition"]
SepRole = Literal["reach", "release"]

START = "start"
FINAL = "final"
GROUP_SEPARATOR = "/"


def steady_name(label: str) -> str:
    """Name of the steady phase in state ``label``: ``dbl-f1`` -> ``dbl-f1-manip``."""
    return f"{label}-manip"


def transition_name(source: str, target: str) -> str:
    """Name of the transition phase from ``source`` to ``target``: ``dbl-f1->co``."""
    return f"{source}->{target}"


@dataclass(frozen=True)
class ChainPhase:
    """A phase of one primitive's chain, before it is placed in a graph.

    ``name`` is the local (unprefixed) name; ``labels`` holds the parsed state labels
    (one for steady, two for transition).
    """

    name: str
    kind: Literal["steady", "transition"]
    labels: tuple[StateLabel, ...]

    @property
    def states(self) -> tuple[str, ...]:
        """The indexed state labels as text."""
        return tuple(str(label) for label in self.labels)

    @property
    def key(self) -> str:
        """The unindexed name used to bind strategies (``sep->dbl-f``, ``co-manip``)."""
        if self.kind == "steady":
            return steady_name(self.labels[0].unindexed)
        return transition_name(self.labels[0].unindexed, self.labels[1].unindexed)


def chain_phases(states: Sequence[str]) -> list[ChainPhase]:
    """Expand an indexed state sequence into its phase chain (steady, transition, ...).

    ``states`` must hold at least one label; labels are parsed with
    :func:`parse_state_label` (``ValueError`` on a bad one).
    """
    return list(_cached_chain(tuple(states)))


@lru_cache(maxsize=256)
def _cached_chain(states: tuple[str, ...]) -> tuple[ChainPhase, ...]:
    labels = [parse_state_label(s) for s in states]
    chain: list[ChainPhase] = []
    for i, label in enumerate(labels):
        if i > 0:
            previous = labels[i - 1]
            chain.append(
                ChainPhase(
                    name=transition_name(str(previous), str(label)),
                    kind="transition",
                    labels=(previous, label),
                )
            )
        chain.append(ChainPhase(name=steady_name(str(label)), kind="steady", labels=(label,)))
    return tuple(chain)


def group_name(arms: str, primitive: str, occurrence: int) -> str:
    """Group prefix of a primitive request: ``dual-push-pull``, ``dual-push-pull#2``.

    ``occurrence`` counts requests with the same arms and type, from 1.
    """
    base = f"{arms}-{primitive}"
    return base if occurrence == 1 else f"{base}#{occurrence}"


def qualified_name(group: str | None, local_name: str) -> str:
    """Graph-unique phase name: ``local_name`` alone, or ``group/local_name``."""
    return local_name if group is None else f"{group}{GROUP_SEPARATOR}{local_name}"


@dataclass(frozen=True)
class Phase:
    """A node of a Contact States Graph.

    Attributes:
        name: unique in the graph (``sep1->dbl-f``, ``dual-pivot/dbl-p1-manip``).
        kind: ``start``, ``final``, ``steady`` or ``transition``.
        states: indexed contact-state labels: one for steady, two (from, to) for
            transition, none for start/final.
        key: unindexed name binding a strategy (``dbl-f->co``); ``start``/``final`` for
            those phases.
        role: ``reach`` for the first ``sep`` steady phase of a primitive, ``release``
            for the last; ``None`` otherwise.
        primitive: primitive type (``push-pull``); ``None`` for start/final.
        primitive_index: position of the primitive in priority order, 0-based.
        arms: ``single`` or ``dual``.
        hand: ``left``/``right`` for a single-arm primitive whose hand is fixed.
    """

    name: str
    kind: PhaseKind
    states: tuple[str, ...] = ()
    key: str = ""
    role: SepRole | None = None
    primitive: str | None = None
    primitive_index: int | None = None
    arms: str | None = None
    hand: str | None = None

    def attributes(self) -> dict[str, Any]:
        """The fields as a plain dict (the node attributes in the graph)."""
        return {name: getattr(self, name) for name in _PHASE_FIELDS}

    @classmethod
    def from_attributes(cls, attributes: dict[str, Any]) -> "Phase":
        """Rebuild a phase from node attributes (lists are accepted for ``states``).

        Attributes that are not Phase fields (e.g. a bound strategy) are ignored.
        """
        data = {name: attributes[name] for name in _PHASE_FIELDS if name in attributes}
        data["states"] = tuple(data.get("states") or ())
        return cls(**data)


_PHASE_FIELDS: tuple[str, ...] = tuple(f.name for f in fields(Phase))

"""The Manipulation Strategy base class and the phase patterns strategies serve.

A Manipulation Strategy (paper Sec. IV-A) is the set {Manip. Info, Transition Condition,
Motion Generator, Objective Motion} the system switches to when it enters a phase of a
Contact States Graph. Here a strategy class *declares*:

- ``serves``: the phases it can run, as :class:`PhasePattern` (the unindexed phase key,
  e.g. ``"dbl-f-manip"`` or ``"sep->dbl-f"``, optionally restricted to a primitive type
  and, for ``sep-manip``, to the reach or release role);
- ``outcomes``: every outcome label its Transition Condition can return (the compiler
  checks that each arc leaving a phase carries one of these);
- ``estimators``: the Manip. Info it needs (names in :mod:`csgc.estimators`).

Behaviour is a life cycle of three hooks, called by the runtime's executor:
``enter(ctx)`` when the phase starts, ``tick(ctx)`` every control tick until it returns
an outcome label, and ``exit(ctx, outcome)`` exactly once when the phase ends: with the
label ``tick`` returned, or with :data:`EXIT_FAILED` (a time limit, a fall, the
controller failing) or :data:`EXIT_INTERRUPTED` (the run was stopped). A declaration
whose behaviour is not implemented says so with ``implemented = False`` and raises
:class:`StrategyNotImplemented` when run.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, ClassVar, Mapping


EXIT_FAILED = "failed"
"""The ``outcome`` of :meth:`ManipulationStrategy.exit` when the task failed in the phase
(a time limit, a fall, the controller failing, an abort)."""
EXIT_INTERRUPTED = "interrupted"
"""The ``outcome`` of :meth:`ManipulationStrategy.exit` when the run was stopped
(SIGINT/SIGTERM) in the phase."""


class StrategyNotImplemented(NotImplementedError):
    """Raised when a strategy that is only declared is asked to run."""


@dataclass(frozen=True)
class PhasePattern:
    """Which phases a strategy serves.

    Attributes:
        key: unindexed phase key, e.g. ``"sep-manip"``, ``"sep->dbl-f"``,
            ``"dbl-f-manip"``, ``"dbl-f->co"``. ``"*"`` matches any key.
        primitive: restrict to phases of this primitive type (``None``: any).
        role: for ``sep-manip`` phases, ``"reach"`` (first sep) or ``"release"``
            (last sep); ``None``: any.
    """

    key: str
    primitive: str | None = None
    role: str | None = None

    def matches(self, phase: Mapping[str, Any]) -> bool:
        """True if the phase (a graph node's attributes) is served by this pattern."""
        if self.key != "*" and phase.get("key") != self.key:
            return False
        if self.primitive is not None and phase.get("primitive") != self.primitive:
            return False
        if self.role is not None and phase.get("role") != self.role:
            return False
        return True

    @property
    def specificity(self) -> int:
        """How narrow the pattern is; the most specific matching pattern wins."""
        return (self.key != "*") * 4 + (self.primitive is not None) * 2 + (self.role is not None)

    def __str__(self) -> str:
        parts = [self.key]
        if self.primitive:
            parts.append(f"primitive={self.primitive}")
        if self.role:
            parts.append(f"role={self.role}")
        return "[" + ", ".join(parts) + "]"


class ManipulationStrategy:
    """Base class of every Manipulation Strategy.

    Subclasses set the class attributes below and register with
    :func:`csgc.strategies.registry.register_strategy`. Construction is cheap and does
    no I/O; the runtime calls :meth:`enter` when the phase starts and :meth:`tick` at
    the control rate until it returns an outcome label.
    """

    name: ClassVar[str] = ""
    family: ClassVar[str] = ""
    description: ClassVar[str] = ""
    serves: ClassVar[tuple[PhasePattern, ...]] = ()
    outcomes: ClassVar[frozenset[str]] = frozenset()
    estimators: ClassVar[tuple[str, ...]] = ()
    implemented: ClassVar[bool] = False

    def enter(self, ctx: Any) -> None:
        """Start the phase: set the Contact-force Controller inputs (Motion Generator)."""
        raise StrategyNotImplemented(
            f"strategy '{self.name}' is declared but its behaviour is not implemented yet"
        )

    def tick(self, ctx: Any) -> str | None:
        """One control tick: update Manip. Info, return an outcome label or None."""
        raise StrategyNotImplemented(
            f"strategy '{self.name}' is declared but its behaviour is not implemented yet"
        )

    def exit(self, ctx: Any, outcome: str) -> None:
        """The phase ends (called once, after the last ``tick``): ``outcome`` is the label
        ``tick`` returned, :data:`EXIT_FAILED` or :data:`EXIT_INTERRUPTED`. Stop what the
        phase started and the next phase must not inherit. Default: nothing (the next
        phase's ``enter`` sets every input it depends on)."""

    failure_reason: str | None = None
    """Why the last outcome was returned, a sentence for the task's failure reason when
    that outcome has no arc in the graph; None: nothing to add."""

    @classmethod
    def describe(cls) -> dict[str, Any]:
        """A JSON-friendly description of the declaration."""
        return {
            "name": cls.name,
            "family": cls.family,
            "description": cls.description,
            "serves": [str(p) for p in cls.serves],
            "outcomes": sorted(cls.outcomes),
            "estimators": list(cls.estimators),
            "implemented": cls.implemented,
        }

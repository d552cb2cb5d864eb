"""The stage machine of a strategy: which of its declared stages it is in, since when.

A strategy whose phase goes through steps (approach, close, settle...) declares their
names once; :class:`Stages` refuses any other name (a misspelt stage is an error at once,
not a branch that never runs) and keeps the sim time (s) the current stage began.
"""

from __future__ import annotations

from collections.abc import Iterable


class Stages:
    """The current stage among ``names`` and the time it began (sim s).

    Before the first :meth:`go` there is no stage: :attr:`now` is None and :meth:`is_`
    is False.
    """

    def __init__(self, names: Iterable[str]) -> None:
        self.names = frozenset(names)
        self.now: str | None = None
        self.t0 = 0.0

    def _check(self, name: str) -> None:
        if name not in self.names:
            raise ValueError(f"unknown stage {name!r}; declared: {', '.join(sorted(self.names))}")

    def go(self, name: str, t: float | None = None) -> None:
        """Switch to stage ``name`` beginning at ``t`` (s); ``t=None`` keeps the time the
        previous stage began."""
        self._check(name)
        self.now = name
        if t is not None:
            self.t0 = float(t)

    def restart(self, t: float) -> None:
        """The current stage begins again at ``t`` (s)."""
        self.t0 = float(t)

    def is_(self, *names: str) -> bool:
        """Whether the current stage is one of ``names`` (each must be declared)."""
        for n in names:
            self._check(n)
        return self.now in names

    def elapsed(self, t: float) -> float:
        """Time (s) since the current stage began, at ``t``."""
        return t - self.t0

    def __repr__(self) -> str:
        return f"Stages({self.now!r} since {self.t0:g} s)"

"""The strategies' per-task context, as the runtime builds it: see
:mod:`csgc.strategies.context` (re-exported here for the runtime's callers)."""

from csgc.strategies.context import PhaseContext, TaskMemory

__all__ = ["PhaseContext", "TaskMemory"]

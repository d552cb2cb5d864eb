"""The run directory (docs/architecture.md, "The run directory"): events, time series, summary.

Everything is flushed as it goes so an interrupted run keeps what happened up to the
interruption:

- ``events.jsonl``: one JSON object per line, written and flushed per event
  (``{"t": sim time s, "type": ..., ...}``);
- ``timeseries.npz``: named 1-D/2-D float arrays sampled at the logging rate (one row per
  sample, first column of every series is ``t``), rewritten atomically every few
  seconds of wall time and at close;
- ``plan.json``: the compiled plan the run executes (``Plan.to_json_dict``: the graphs,
  the objects' kinds, ``--set`` overrides applied), written once at start;
- ``summary.json``: rewritten atomically at start (``"status": "running"``), after every
  task and at close; ``"interrupted": true`` when the run was stopped early.
"""

from __future__ import annotations

import io
import json
import math
import time
from pathlib import Path
from typing import Any

import numpy as np

from csgc.atomic_write import write_atomic


def _jsonable(value: Any) -> Any:
    """Numpy scalars/arrays and non-finite floats made JSON-safe."""
    if isinstance(value, dict):
        return {str(k): _jsonable(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_jsonable(v) for v in value]
    if isinstance(value, np.ndarray):
        return _jsonable(value.tolist())
    if isinstance(value, np.generic):
        return _jsonable(value.item())
    if isinstance(value, float) and not math.isfinite(value):
        return None
    return value


class RunLog:
    """Writer of one run directory."""

    def __init__(self, out_dir: str | Path, flush_every_s: float = 2.0) -> None:
        self.dir = Path(out_dir)
        self.dir.mkdir(parents=True, exist_ok=True)
        self._events = open(self.dir / "events.jsonl", "w", encoding="utf-8")
        self._series: dict[str, list[list[float]]] = {}
        self._flush_every_s = flush_every_s
        self._last_flush = time.monotonic()
        self.summary: dict[str, Any] = {}
        self.closed = False

    def event(self, t: float, type_: str, **fields: Any) -> dict[str, Any]:
        """Append one event (sim time ``t`` in s) and flush it to disk."""
        record = {"t": round(float(t), 6), "type": type_, **_jsonable(fields)}
        self._events.write(json.dumps(record) + "\n")
        self._events.flush()
        return record

    def sample(self, name: str, t: float, values: Any) -> None:
        """Append one row ``[t, *values]`` to series ``name``."""
        row = [float(t)] + [float(v) for v in np.atleast_1d(np.asarray(values, dtype=float))]
        self._series.setdefault(name, []).append(row)
        if time.monotonic() - self._last_flush > self._flush_every_s:
            self.flush_timeseries()

    def flush_timeseries(self) -> None:
        buf = io.BytesIO()
        arrays = {name: np.asarray(rows, dtype=float) for name, rows in self._series.items()}
        np.savez_compressed(buf, **arrays)
        write_atomic(self.dir / "timeseries.npz", buf.getvalue())
        self._last_flush = time.monotonic()

    def write_plan(self, plan: dict[str, Any]) -> None:
        """Write ``plan.json`` (the compiled plan as a JSON-ready dict)."""
        write_atomic(self.dir / "plan.json", json.dumps(_jsonable(plan), indent=1) + "\n")

    def write_summary(self, summary: dict[str, Any]) -> None:
        self.summary = summary
        write_atomic(self.dir / "summary.json", json.dumps(_jsonable(summary), indent=2) + "\n")

    def close(self) -> None:
        if self.closed:
            return
        self.flush_timeseries()
        self._events.close()
        self.closed = True

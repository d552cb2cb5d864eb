"""Plots are drawn from any valid run directory."""

import pytest

from csgc.runtime.plots import plot_run
from csgc.runtime.run_log import RunLog


def test_plots_from_a_run_directory(tmp_path):
    log = RunLog(tmp_path, flush_every_s=0.0)
    log.event(0.0, "run_started")
    log.event(0.1, "phase_entered", phase="sep1-manip")
    for i in range(50):
        t = i * 0.02
        log.sample("wrench_right_hand", t, [i, 0, 0, 0, 0, 0])
        log.sample("estimate/push/resistance_force_n", t, [7.0 + i / 100])
    log.write_summary({"file": "x.yaml", "sim_time_s": 1.0, "tasks": [{
        "name": "push", "success": True, "truth": {"resistance_force_n": 7.5},
        "phases": [{"phase": "sep1-manip", "t_start": 0.1, "t_end": 0.6},
                   {"phase": "sep1->dbl-f", "t_start": 0.6, "t_end": 1.0}]}]})
    log.close()
    written = plot_run(tmp_path)
    assert sorted(p.name for p in written) == ["estimates.png", "forces.png", "phases.png"]
    for p in written:
        assert p.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and p.stat().st_size > 5000

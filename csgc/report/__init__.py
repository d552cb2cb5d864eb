"""``csgc report RUN_DIR``: Table I, Fig. 9-style plots and the graphs' paths of one run.

:func:`build_report` reads a run directory (:mod:`csgc.report.rundir`), compares every
estimate with the simulator's truth and the paper's Table I (:mod:`csgc.report.table`),
draws the phase timeline and Fig. 9 (alpha-delta) (:mod:`csgc.report.figures`) and each
task's graph with the arcs taken (:mod:`csgc.report.graphs`), and writes ``report.md``,
``report.json`` and a self-contained ``report.html`` (:mod:`csgc.report.writers`) into
the output directory (default ``RUN_DIR/report``). Any subset of tasks works: what a run
has no data for is left out with a line saying so.
"""

from __future__ import annotations

from pathlib import Path

from csgc.report.rundir import RunData, RunDirError, load_run

__all__ = ["RunData", "RunDirError", "build_report", "load_run"]


def build_report(run_dir: str | Path, out_dir: str | Path | None = None) -> list[Path]:
    """Write the report of ``run_dir`` into ``out_dir``; returns the files written.

    Raises :class:`RunDirError` when ``run_dir`` is not a readable run directory.
    """
    from csgc.report import figures, graphs, outcomes, table
    from csgc.report.writers import Report, write_report

    run = load_run(run_dir)
    out = Path(out_dir) if out_dir is not None else run.path / "report"
    out.mkdir(parents=True, exist_ok=True)
    rows = table.paper_rows(run)
    figs = [figures.phase_timeline(run, out / "timeline.png"),
            figures.rising_figure(run, out / "fig9-alpha-rising.png"),
            figures.tumbling_figure(run, out / "fig9-beta-tumbling.png"),
            figures.grasp_figure(run, out / "fig9-gamma-delta-grasp.png")]
    drawings = [graphs.draw_task_graph(run, t, out) for t in run.tasks]
    rep = Report(run_dir=run.path, summary=run.summary, table=rows,
                 others=table.other_rows(run, rows), untested=table.untested_estimates(run),
                 grasps=table.grasp_rows(run), figures=figs, graphs=drawings,
                 notes=list(run.notes), tasks=outcomes.task_rows(run),
                 recoveries=outcomes.recovery_rows(run))
    return write_report(rep, out)

"""The plots of a run directory: one band per task in run order with a legend of the
strategies and no empty row; force plots with the phase boundaries named; one estimate
figure per task with only the estimates that have a truth, each against it."""

import pytest

from csgc.runtime.plots import plot_run
from csgc.runtime.run_log import RunLog

TASKS = [  # name, [(phase, strategy, t0, t1)], estimates
    ("push", [("sep1-manip", "reach", 0.1, 0.6), ("sep1->dbl-f", "grasp", 0.6, 1.0),
              ("dbl-f-manip", "push-pull", 1.0, 2.0)], True),
    ("open door", [("sep1-manip", "reach", 2.0, 2.0)], False),  # 0 s: ends at once
    ("lift", [("sep1-manip", "reach", 2.0, 2.5), ("sep1->dbl-f1", "grasp", 2.5, 3.0)], True),
]


@pytest.fixture()
def run_dir(tmp_path):
    log = RunLog(tmp_path)
    log.event(0.0, "run_started")
    tasks = []
    for name, phases, has_estimates in TASKS:
        log.event(phases[0][2], "task_started", task=name)
        for phase, strategy, t0, _ in phases:
            log.event(t0, "phase_entered", task=name, phase=phase, strategy=strategy)
        tasks.append({"name": name, "success": name != "open door", "reason": "grasp failed",
                      "truth": {"resistance_force_n": 7.5, "mass_kg": 3.0},
                      "phases": [{"phase": p, "t_start": a, "t_end": b} for p, _, a, b in phases]})
    for i in range(150):
        t = i * 0.02
        log.sample("wrench_right_hand", t, [i, 0, 0, 0, 0, 0])
        log.sample("wrench_left_foot", t, [0, 0, 300, 0, 0, 0])
        if 0.5 <= t < 2.0:
            log.sample("estimate/push/resistance_force_n", t, [7.0 + (t - 0.5) / 3])
            log.sample("estimate/push/resistance_force_se_n", t, [0.1])
            log.sample("estimate/push/resistance_samples", t, [i])
        if t >= 2.6:
            log.sample("estimate/lift/mass_kg", t, [2.9])
            log.sample("estimate/lift/mass_std_kg", t, [0.01])
    log.write_summary({"file": "x.yaml", "sim_time_s": 3.0, "tasks": tasks})
    log.close()
    return tmp_path


def test_the_files_one_force_and_estimate_figure_per_task(run_dir):
    written = plot_run(run_dir)
    assert [p.name for p in written] == [
        "phases.png", "forces-push.png", "forces-lift.png",  # the 0 s task has no force span
        "estimates-push.png", "estimates-lift.png"]
    for p in written:
        assert p.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and p.stat().st_size > 5000


def _figures(run_dir):
    figs = {}
    plot_run(run_dir, on_figure=lambda path, fig: figs.__setitem__(path.name, fig))
    return figs


def test_phases_one_band_per_task_in_run_order_with_a_strategy_legend(run_dir):
    fig = _figures(run_dir)["phases.png"]
    axes = fig.axes
    assert [ax.get_title(loc="left").split("  ")[0] for ax in axes] == [t[0] for t in TASKS]
    legend = fig.legends[0]
    assert [t.get_text() for t in legend.get_texts()] == ["reach", "grasp", "push-pull"]
    assert legend.get_title().get_text() == "Manipulation Strategy"
    push, door, lift = axes
    assert len(push.patches) == 3 and len(lift.patches) == 2
    assert all(p.get_width() > 0 for ax in axes for p in ax.patches)
    assert {t.get_text() for t in push.texts} >= {"sep1-manip", "dbl-f-manip"}
    # the 0 s task: no bar, but its band says why instead of staying empty
    assert len(door.patches) == 0
    assert any("no phase lasted" in t.get_text() and "grasp failed" in t.get_text()
               for t in door.texts)
    # each band on its own time axis: the task's span
    assert push.get_xlim() == pytest.approx((0.1, 2.0))
    assert lift.get_xlim() == pytest.approx((2.0, 3.0))


def test_force_plots_name_each_phase_boundary(run_dir):
    fig = _figures(run_dir)["forces-push.png"]
    wrist, ankle = fig.axes
    assert {t.get_text().strip() for t in wrist.texts} == {"sep1-manip", "sep1->dbl-f",
                                                           "dbl-f-manip"}
    boundaries = sorted(line.get_xdata()[0] for line in wrist.lines
                        if line.get_linestyle() == ":")
    assert boundaries == pytest.approx([0.1, 0.6, 1.0])
    assert wrist.get_ylabel().startswith("wrist") and ankle.get_ylabel().startswith("ankle")


def test_estimates_only_those_with_a_truth_each_against_it(run_dir):
    figs = _figures(run_dir)
    push = figs["estimates-push.png"]
    assert len(push.axes) == 1  # not the standard error, not the sample count
    ax = push.axes[0]
    title = ax.get_title(loc="left")
    assert title.startswith("resistance_force_n: 7.493 vs truth 7.5 (error -0.00667")
    truth = [line for line in ax.lines if line.get_linestyle() == "--"]
    assert len(truth) == 1 and set(truth[0].get_ydata()) == {7.5}
    lift = figs["estimates-lift.png"].axes
    assert len(lift) == 1 and lift[0].get_title(loc="left").startswith("mass_kg: 2.9 vs truth 3")


def test_the_report_timeline_is_the_same_phase_bands(run_dir, tmp_path, monkeypatch):
    from csgc.report import figures
    from csgc.report.rundir import load_run

    seen = {}
    save = figures._save

    def spy(fig, path, laid_out=False):
        seen.update(fig=fig, laid_out=laid_out)
        return save(fig, path, laid_out)

    monkeypatch.setattr(figures, "_save", spy)
    info = figures.phase_timeline(load_run(run_dir), tmp_path / "timeline.png")
    assert info.path.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert seen["laid_out"]  # its legend placement is kept
    assert [ax.get_title(loc="left").split("  ")[0] for ax in seen["fig"].axes] == \
        [t[0] for t in TASKS]
    assert seen["fig"].legends[0].get_title().get_text() == "Manipulation Strategy"

"""csgc report: Table I, figures and graphs from a small synthetic run directory."""

import json
import shutil
from pathlib import Path

import numpy as np
import pytest
from typer.testing import CliRunner

from csgc.cli import app
from csgc.compiler import compile_file
from csgc.report import RunDirError, build_report, load_run
from csgc.report.graphs import run_path
from csgc.report.table import grasp_rows, other_rows, paper_rows
from csgc.runtime.timeseries import TimeseriesWriter

runner = CliRunner()


def _cart_task_plan():
    return compile_file(Path(__file__).parents[2] / "tasks" / "cart-push.yaml").to_json_dict()["tasks"][0]


def _task(name, obj, estimates, truth, success=True, with_phases=True):
    phases = []
    if with_phases:
        seq = [("sep1-manip", "done"), ("sep1->dbl-f", "contact"), ("dbl-f-manip", "done"),
               ("dbl-f->sep2", "released"), ("sep2-manip", "done")]
        phases = [{"phase": p, "t_start": 10.0 * i, "t_end": 10.0 * i + 9.0, "outcome": o}
                  for i, (p, o) in enumerate(seq)]
    return {"name": name, "object": obj, "success": success, "reason": "", "phases": phases,
            "estimates": estimates, "truth": truth, "errors": {}, "truth_t_s": {}}


def _write_run(path, tasks, plan_tasks, objects, events=(), series=None):
    path.mkdir(parents=True, exist_ok=True)
    summary = {"file": "tasks/x.yaml", "robot": "hrp2box", "seed": 0, "status": "finished",
               "sim_time_s": 60.0, "fell": False, "interrupted": False, "tasks": tasks,
               "skipped_tasks": []}
    (path / "summary.json").write_text(json.dumps(summary))
    plan = {"objects": {k: {"kind": v} for k, v in objects.items()}, "tasks": plan_tasks}
    (path / "plan.json").write_text(json.dumps(plan))
    (path / "events.jsonl").write_text("".join(json.dumps(e) + "\n" for e in events))
    writer = TimeseriesWriter(path)
    for name, rows in (series or {"imu_tilt_deg": np.zeros((3, 2))}).items():
        for row in np.asarray(rows, dtype=float):
            writer.sample(name, row[0], row[1:])
    writer.close()
    return path


def _plan_task(name, obj):
    t = dict(_cart_task_plan())
    t.update(name=name, object=obj)
    return t


CART1 = {"resistance_force_n": 7.6, "resistance_moment_nm": 0.78}
CART_TRUTH = {"resistance_force_n": 7.5, "resistance_moment_nm": 0.8, "mass_kg": 12.0}


@pytest.fixture
def paper_run(tmp_path):
    """Two cart tasks, a basket, a door: like the paper's tasks 1, 2, 4, 5."""
    tasks = [
        _task("push-empty", "cart", CART1, CART_TRUTH),
        _task("carry", "basket", {"mass_kg": 7.6, "com_root_m": [0.33, 0.0, 0.1],
                                  "com_m": [0.03, 0.01, 0.1], "rising_time_s": 12.0},
              {"mass_kg": 7.7, "com_root_m": [0.32, 0.0, 0.1], "com_m": [0.03, 0.01, 0.1]}),
        _task("door", "door", {"hinge_resistance_nm": 1.1, "operational_force_n": 2.0},
              {"hinge_resistance_nm": 1.0}),
        _task("push-out", "cart", {"resistance_force_n": 12.0, "resistance_moment_nm": 1.3},
              {"resistance_force_n": 12.5, "resistance_moment_nm": 1.3}),
    ]
    events = [
        {"t": 5.0, "type": "sim_grasp", "hand": "right_hand", "event": "weld-on"},
        {"t": 4.0, "type": "estimate", "task": "door", "grasp_state": {"right_hand": "fail1"},
         "grasp_distances": {"right_hand": {"success": 1.0, "fail1": 0.01, "fail2": 1.2}}},
        {"t": 6.0, "type": "grasp_classified", "task": "door", "t_close": 5.5,
         "hands": {"right_hand": {"label": "success",
                                  "distances_rad": {"success": 0.05, "fail1": 1.1, "fail2": 0.2},
                                  "q_rad": [0.45, 0.45],
                                  "references_rad": {"success": [0.46, 0.46], "fail1": [1.2, 1.2],
                                                     "fail2": [0.29, 0.29]}}}},
        {"t": 6.0, "type": "estimate", "task": "door", "grasp_state": {"right_hand": "success"},
         "grasp_distances": {"right_hand": {"success": 0.05, "fail1": 1.1, "fail2": 0.2}}},
    ]
    t = np.linspace(0.0, 20.0, 201)
    lift = np.clip((t - 8.0) * 30.0, 0.0, 75.0)
    series = {"estimator/carry/oe_reaction/lifting_force_n": np.column_stack([t, lift]),
              "estimator/carry/oe_reaction/weight_n": np.column_stack([t, np.full_like(t, 75.)]),
              "fingers_right_hand": np.column_stack([t, np.full_like(t, 0.45),
                                                     np.full_like(t, 0.44)])}
    objects = {"cart": "cart", "basket": "basket", "door": "door"}
    plan = [_plan_task(x["name"], x["object"]) for x in tasks]
    return _write_run(tmp_path / "run", tasks, plan, objects, events, series)


def test_table_rows_match_tasks_by_kind_and_order(paper_run):
    rows = {r.label: r for r in paper_rows(load_run(paper_run))}
    assert list(rows) == ["Cart Res. Force (Task 1)", "Cart Res. Moment (Task 1)",
                          "Basket Mass (Task 2)", "Basket COM, root-link frame (Task 2)",
                          "Cart Res. Force (Task 5)", "Cart Res. Moment (Task 5)"]
    f1 = rows["Cart Res. Force (Task 1)"]
    assert (f1.task, f1.estimate, f1.truth, f1.paper) == ("push-empty", 7.6, 7.5, 7.498)
    assert f1.error_pct == pytest.approx(100 * 0.1 / 7.5)
    assert rows["Cart Res. Force (Task 5)"].task == "push-out"
    assert rows["Cart Res. Force (Task 5)"].error_pct == pytest.approx(-4.0)
    mass = rows["Basket Mass (Task 2)"]
    assert mass.paper_error_pct == pytest.approx(-0.818, abs=1e-3)  # the paper's own 0.818 %
    com = rows["Basket COM, root-link frame (Task 2)"]
    assert com.error_abs == pytest.approx(0.01)


def test_other_estimates_with_a_truth_and_grasps_against_the_sim(paper_run):
    run = load_run(paper_run)
    others = other_rows(run, paper_rows(run))
    assert [(r.task, r.key) for r in others] == [("carry", "com_m"),
                                                 ("door", "hinge_resistance_nm")]
    assert others[1].error_pct == pytest.approx(10.0)
    grasps = grasp_rows(run)
    assert [(g["label"], g["sim_holding"], g["agrees"]) for g in grasps] == \
        [("fail1", False, True), ("success", True, True)]


def test_cart_only_run_shows_its_rows_and_says_what_is_not_drawn(tmp_path):
    run_dir = _write_run(tmp_path / "cart", [_task("push-cart", "cart", CART1, CART_TRUTH)],
                         [_plan_task("push-cart", "cart")], {"cart": "cart"})
    rows = paper_rows(load_run(run_dir))
    assert [r.label for r in rows] == ["Cart Res. Force (Task 1)", "Cart Res. Moment (Task 1)"]
    build_report(run_dir)
    md = (run_dir / "report" / "report.md").read_text()
    assert "Fig. 9 (α)" in md and "Not drawn: no basket lift" in md
    assert "Not drawn: no shelf push" in md and "Not drawn: no door grasp" in md
    assert "7.6 N" in md and "+1.33 %" in md


def test_a_task_the_run_did_not_reach_is_shown_as_not_run(tmp_path):
    run_dir = _write_run(tmp_path / "r", [_task("a", "cart", CART1, CART_TRUTH)],
                         [_plan_task("a", "cart"), _plan_task("b", "cart")], {"cart": "cart"})
    rows = paper_rows(load_run(run_dir))
    assert [r.status for r in rows] == ["ok", "ok", "not run", "not run"]


def test_report_files_and_self_contained_html(paper_run, tmp_path):
    out = tmp_path / "out"
    paths = build_report(paper_run, out)
    assert [p.name for p in paths] == ["report.md", "report.json", "report.html"]
    page = (out / "report.html").read_text()
    assert page.count("data:image/png;base64,") >= 3  # timeline, alpha, gamma/delta (+ graphs)
    assert 'src="timeline.png"' not in page
    data = json.loads((out / "report.json").read_text())
    assert data["format"] == "csgc-report"
    figures = {f["key"]: f for f in data["figures"]}
    assert figures["alpha"]["path"] == "fig9-alpha-rising.png"
    assert figures["beta"]["path"] is None and "shelf" in figures["beta"]["missing"]
    assert figures["gamma_delta"]["path"] is not None
    assert (out / "fig9-alpha-rising.png").read_bytes()[:4] == b"\x89PNG"


def test_run_path_numbers_the_arcs_in_run_order(paper_run):
    run = load_run(paper_run)
    task = run.tasks[0]
    steps = run_path(run.task_plan(task["name"]), task)
    assert [(s.number, s.source, s.outcome, s.target) for s in steps] == [
        (1, "start", "begin", "sep1-manip"), (2, "sep1-manip", "done", "sep1->dbl-f"),
        (3, "sep1->dbl-f", "contact", "dbl-f-manip"), (4, "dbl-f-manip", "done", "dbl-f->sep2"),
        (5, "dbl-f->sep2", "released", "sep2-manip"), (6, "sep2-manip", "done", "final")]


@pytest.mark.skipif(shutil.which("dot") is None, reason="Graphviz dot not installed")
def test_graphs_are_drawn_with_graphviz(paper_run, tmp_path):
    build_report(paper_run, tmp_path / "o")
    assert (tmp_path / "o" / "graph-push-empty.png").read_bytes()[:4] == b"\x89PNG"


def test_load_run_refuses_what_is_not_a_run_dir(tmp_path):
    with pytest.raises(RunDirError, match="not a directory"):
        load_run(tmp_path / "nope")
    with pytest.raises(RunDirError, match="no summary.json"):
        load_run(tmp_path)
    (tmp_path / "summary.json").write_text("{not json")
    with pytest.raises(RunDirError, match="cannot be read"):
        load_run(tmp_path)


def test_cli_report_exit_codes(paper_run, tmp_path):
    ok = runner.invoke(app, ["report", str(paper_run), "-o", str(tmp_path / "rep")])
    assert ok.exit_code == 0, ok.output
    assert (tmp_path / "rep" / "report.html").is_file()
    missing = runner.invoke(app, ["report", str(tmp_path / "missing")])
    assert missing.exit_code == 2
    assert "not a directory" in missing.output and "Traceback" not in missing.output
    (tmp_path / "bad").mkdir()
    (tmp_path / "bad" / "summary.json").write_text("[1, 2")
    bad = runner.invoke(app, ["report", str(tmp_path / "bad")])
    assert bad.exit_code == 2 and "cannot be read" in bad.output


def test_tasks_objectives_and_recoveries_are_reported_in_run_order(tmp_path):
    from csgc.report.outcomes import objective_text, recovery_rows, task_rows

    cart = _task("push-cart-out", "cart", {}, {})
    cart["objective_truth"] = {"kind": "velocity", "met": True, "position_error_m": 0.014,
                               "distance_m": 4.986, "outside_room": True,
                               "loads": {"basket": True}}
    cart["contacts_truth"] = [{"parts": ["cart/cart", "door/door"], "t_start_s": 194.4,
                               "t_end_s": 197.6, "peak_normal_n": 236.9}]
    events = [{"t": 17.6, "type": "phase_left", "task": "open-door", "phase": "sep1->dbl-f",
               "outcome": "grasp-failed", "next": "dbl-f->sep2"},
              {"t": 20.0, "type": "phase_left", "task": "open-door", "phase": "dbl-f->sep2",
               "outcome": "released", "next": "sep2-manip"},
              {"t": 194.9, "type": "unexpected_contact", "task": "push-cart-out",
               "push_force_n": 16.4, "expected_n": 12.3}]
    _write_run(tmp_path / "run", [cart], [_cart_task_plan()], {"cart": {"kind": "cart"}},
               events=events)
    run = load_run(tmp_path / "run")
    assert [r["kind"] for r in recovery_rows(run)] == ["grasp-failed", "truth-contact",
                                                       "unexpected-contact"]
    assert "16.4 N" in recovery_rows(run)[2]["text"]
    assert recovery_rows(run)[1]["text"] == (
        "truth: cart touched door/door until 197.6 s (peak 237 N)")
    row = task_rows(run)[0]
    assert row["success"] and row["objective"] == (
        "met (1.4 cm, moved 4.986 m, outside the room, basket still on board)")
    assert objective_text({"met": False, "loads": {"basket": False}}) == \
        "NOT met (basket FELL OFF)"
    text = (Path(build_report(tmp_path / "run", tmp_path / "rep")[0])).read_text()
    assert "## Tasks" in text and "unexpected contact" in text


def test_a_blocked_push_and_its_re_plan_are_reported(tmp_path):
    from csgc.report.outcomes import recovery_rows

    cart = _task("push-cart-around", "cart", {}, {})
    events = [{"t": 23.7, "type": "push_blocked", "task": "push-cart-around",
               "push_force_n": 74.3, "expected_n": 8.5},
              {"t": 23.7, "type": "obstacle_estimated", "task": "push-cart-around",
               "xy": [1.73, -0.061], "along_bound_m": 0.03, "lateral_bound_m": 0.074},
              {"t": 23.7, "type": "push_replanned", "task": "push-cart-around", "side": "left",
               "waypoints": [[1.2, 0.0, 0.0]] * 4}]
    _write_run(tmp_path / "run", [cart], [_cart_task_plan()], {"cart": {"kind": "cart"}},
               events=events)
    rows = recovery_rows(load_run(tmp_path / "run"))
    assert [r["kind"] for r in rows] == ["obstacle"] * 3
    assert "74.3 N where 8.5 N" in rows[0]["text"] and "without letting go" in rows[0]["text"]
    assert "(1.73, -0.06) m" in rows[1]["text"] and "0.07 m across" in rows[1]["text"]
    assert "re-planned" in rows[2]["text"] and "left" in rows[2]["text"]

"""The compiler binds a strategy to every phase and refuses what cannot run."""

from __future__ import annotations

from pathlib import Path

import pytest

from csgc.compiler import CompileContext, compile_file
from csgc.plan import Plan
from csgc.spec import SpecError
from csgc.strategies import REGISTRY, ManipulationStrategy, PhasePattern, StrategyRegistry

ROOT = Path(__file__).resolve().parents[1]
PAPER = ROOT / "tasks" / "paper-experiment.yaml"


@pytest.fixture(scope="module")
def ctx() -> CompileContext:
    return CompileContext.default()


def _registry_without(name: str) -> StrategyRegistry:
    reg = StrategyRegistry()
    for cls in REGISTRY:
        if cls.name != name:
            reg.add(cls)
    return reg


def test_paper_experiment_compiles_in_order(ctx):
    plan = compile_file(PAPER, (), ctx)
    assert [t.object for t in plan.tasks] == ["cart", "basket", "shelf", "door", "cart"]
    shelf = plan.task("move-shelf")
    assert [p["type"] for p in shelf.primitives] == ["push-pull", "pivot"]
    assert shelf.next_phase("dual-push-pull/sep2-manip", "switch") == "dual-pivot/sep1-manip"
    assert shelf.next_phase("dual-pivot/dbl-f2-manip", "not-converged") == "dual-pivot/dbl-f1->dbl-p1"
    door = plan.task("open-door")
    assert door.next_phase("sep1->dbl-f", "grasp-failed") == "dbl-f->sep2"
    assert door.next_phase("sep2-manip", "retry") == "sep1-manip"
    assert door.phase("sep1->dbl-f").strategy == "grasp"
    assert door.phase("sep1->dbl-f").estimators == ("grasp_state",)


def test_plan_json_round_trips(ctx):
    plan = compile_file(PAPER, (), ctx)
    again = Plan.model_validate(plan.to_json_dict())
    assert again == plan
    g = again.task("move-shelf").graph()
    assert g.number_of_nodes() == len(again.task("move-shelf").phases)


def test_priority_decides_the_order_not_the_list(ctx, tmp_path):
    text = PAPER.read_text()
    swapped = text.replace("priority: 1", "priority: 9", 1)
    f = tmp_path / "swapped.yaml"
    f.write_text(swapped)
    plan = compile_file(f, (), ctx)
    assert [p["type"] for p in plan.task("move-shelf").primitives] == ["pivot", "push-pull"]


def test_phase_without_strategy_is_an_error(ctx):
    no_carry = CompileContext(ctx.library, _registry_without("carry"), ctx.known_robots)
    with pytest.raises(SpecError) as err:
        compile_file(PAPER, (), no_carry)
    messages = [d.message for d in err.value.diagnostics]
    assert any("no strategy serves phase 'co-manip'" in m for m in messages)
    assert all(d.line >= 1 for d in err.value.diagnostics)


def test_arc_outcome_the_strategy_cannot_return_is_an_error(ctx):
    reg = _registry_without("grasp")

    @reg.add
    class SilentGrasp(ManipulationStrategy):  # never reports a failed grasp
        name = "silent-grasp"
        serves = (PhasePattern("sep->dbl-f"),)
        outcomes = frozenset({"contact"})

    with pytest.raises(SpecError) as err:
        compile_file(PAPER, (), CompileContext(ctx.library, reg, ctx.known_robots))
    assert any("never returns 'grasp-failed'" in d.message for d in err.value.diagnostics)


def test_unknown_robot_is_reported_with_known_ones(tmp_path, ctx):
    f = tmp_path / "r.yaml"
    f.write_text(PAPER.read_text().replace("robot: hrp2box", "robot: hrp2bx"))
    with pytest.raises(SpecError) as err:
        compile_file(f, (), ctx)
    d = err.value.diagnostics[0]
    assert "hrp2bx" in d.message and "hrp2box" in (d.hint or "") + d.message


def test_grasp_slip_must_name_a_hand_the_task_grasps_with(tmp_path, ctx):
    text = PAPER.read_text()
    anchor = '  - {task: open-door, phase: "sep1->dbl-f", kind: early-grasp}\n'
    assert anchor in text
    line = text[: text.index(anchor) + len(anchor)].count("\n") + 1  # the inserted line
    slip = "  - {task: open-door, phase: dbl-f-manip, kind: grasp-slip, hand: %s}\n"
    ok = tmp_path / "slip.yaml"
    ok.write_text(text.replace(anchor, anchor + slip % "right"))
    plan = compile_file(ok, (), ctx)
    assert plan.simulation.faults[-1]["kind"] == "grasp-slip"
    bad = tmp_path / "slip-left.yaml"
    bad.write_text(text.replace(anchor, anchor + slip % "left"))
    with pytest.raises(SpecError) as err:
        compile_file(bad, (), ctx)
    d = err.value.diagnostics[0]
    assert "does not grasp with the left hand" in d.message and d.hint == "its hands: right"
    assert d.line == line and d.yaml_path.endswith(".hand")

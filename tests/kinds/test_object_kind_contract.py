"""The object-kind contract: one bundle per kind, every behaviour hook declared."""

from __future__ import annotations

import re
import subprocess
import sys
import typing
from pathlib import Path

import pytest

from csgc import object_kinds
from csgc.strategies.kinds import ObjectBehaviour, behaviour_for
from csgc.strategies.kinds import capabilities

ROOT = Path(__file__).resolve().parents[2]
STRATEGIES = ROOT / "csgc" / "strategies"
BUILT_IN = {"cart", "basket", "shelf", "door", "box"}


def test_every_task_file_model_has_its_bundle_and_back():
    from csgc.spec.models import OBJECT_KINDS, TaskObject

    union = typing.get_args(typing.get_args(TaskObject)[0])
    by_kind = {typing.get_args(m.model_fields["kind"].annotation)[0]: m for m in union}
    assert set(by_kind) == set(OBJECT_KINDS) == BUILT_IN <= set(object_kinds.known())
    for name in BUILT_IN:
        bundle = object_kinds.get(name)
        assert bundle.spec_class() is by_kind[name]
        assert type(bundle.sim()).kind == name
        assert behaviour_for(name).kind == name
        assert bundle.solid_function() is not None


def test_a_second_bundle_of_a_name_is_refused_and_an_unknown_name_lists_the_known():
    with pytest.raises(ValueError, match="already registered"):
        object_kinds.register(object_kinds.ObjectKindBundle(name="cart"))
    with pytest.raises(ValueError, match="unknown objectives"):
        object_kinds.register(object_kinds.ObjectKindBundle(name="x", objectives={"fly"}))
    assert "x" not in object_kinds.known()
    with pytest.raises(object_kinds.UnknownObjectKind, match="known: basket, box, cart, door"):
        object_kinds.get("crate")
    with pytest.raises(KeyError, match="no behaviour for object kind 'crate'"):
        behaviour_for("crate")


def test_a_run_without_its_plan_tells_the_kind_from_its_truths():
    assert object_kinds.kind_from_truth({"hinge_deg": 3, "mass_kg": 1}) == "door"
    assert object_kinds.kind_from_truth({"tilt_deg": 1, "resistance_force_n": 2}) == "shelf"
    assert object_kinds.kind_from_truth({"tilt_deg": 1, "com_height_m": 0.3}) == "box"
    assert object_kinds.kind_from_truth({"com_world_m": 0, "mass_kg": 1}) == "basket"
    assert object_kinds.kind_from_truth({"resistance_force_n": 2}) == "cart"
    assert object_kinds.kind_from_truth({"mass_kg": 1}) is None


def _sources():
    return {p: p.read_text() for p in STRATEGIES.rglob("*.py")}


def test_no_strategy_probes_a_behaviour_or_branches_on_a_kind_name():
    names = "|".join(sorted(BUILT_IN))
    for path, text in _sources().items():
        rel = path.relative_to(ROOT)
        assert not re.search(r"(getattr|hasattr)\((self\.)?kind\b", text), rel
        assert not re.search(rf"""\[["']kind["']\]\s*(==|!=|in)\s*\(?["']({names})""", text), rel
        assert not re.search(rf"""\.get\(["']kind["']\)\s*(==|!=)""", text), rel


def _declared() -> set[str]:
    out = set(dir(ObjectBehaviour))
    for proto in (capabilities.Hinged, capabilities.BarLocated, capabilities.Pivotable):
        out |= set(vars(proto)) | set(getattr(proto, "__annotations__", {}))
    return out


def test_every_hook_a_strategy_reads_is_declared():
    declared = _declared()
    used = set()
    for path, text in _sources().items():
        if path.parent.name == "kinds":
            continue  # the behaviours themselves
        used |= set(re.findall(r"\bself\.kind\.(\w+)", text))
        used |= set(re.findall(r"\bkind\.(\w+)\(", text))
    assert used, "the scan found no hooks: the pattern is out of date"
    assert used - declared == set()


def test_defaults_of_the_base_behaviour_are_those_the_strategies_assumed():
    base = ObjectBehaviour()
    assert (base.approach_search_m, base.grasp_servo_s, base.bar_search_m,
            base.depth_search_m, base.touch_backoff_m) == (0.0, 0.0, 0.0, 0.0, 0.0)
    assert (base.tumbling_threshold_deg, base.tumbling_release_deg) == (5.0, 3.0)
    assert base.moment_model == "auto" and base.identification_s == 4.0
    assert base.retreat_withdraws_raised_hands and not base.release_eases_to_measured
    assert base.reach_for({}) is None and base.place_pose({}, None) is None
    assert base.handle_of({}, "left_hand") == "left"


def test_validate_imports_no_simulator():
    code = ("import sys; from csgc.spec import load_task_file; from csgc import object_kinds;"
            "load_task_file('tasks/paper-experiment.yaml');"
            "[object_kinds.get(k).solid_function() for k in object_kinds.known()];"
            "print('mujoco' in sys.modules)")
    out = subprocess.run([sys.executable, "-c", code], cwd=ROOT, capture_output=True,
                         text=True, check=True)
    assert out.stdout.strip() == "False"


KIND_PLUGIN = '''
from csgc.object_kinds import ObjectKindBundle
from csgc.strategies.kinds.base import ObjectBehaviour


class CrateBehaviour(ObjectBehaviour):
    kind = "crate"
    reach_m = 0.35


CRATE = ObjectKindBundle(name="crate", behaviour=CrateBehaviour,
                         truth_keys=frozenset({"pose_xyz_yaw"}))
'''


def test_an_object_kind_plugin_is_registered_only_when_asked(tmp_path):
    (tmp_path / "csgc_crate_plugin.py").write_text(KIND_PLUGIN)
    info = tmp_path / "csgc_crate_plugin-0.1.dist-info"
    info.mkdir()
    (info / "METADATA").write_text("Metadata-Version: 2.1\nName: csgc-crate-plugin\n"
                                   "Version: 0.1\n")
    (info / "entry_points.txt").write_text("[csgc.object_kinds]\ncrate = csgc_crate_plugin:CRATE\n")
    code = (f"import sys; sys.path.insert(0, {str(tmp_path)!r})\n"
            "from csgc import object_kinds\n"
            "from csgc.strategies.kinds import behaviour_for\n"
            "before = 'crate' in object_kinds.known()\n"
            "loaded = object_kinds.load_plugin_kinds()\n"
            "again = object_kinds.load_plugin_kinds()\n"
            "print(before, loaded, again, behaviour_for('crate').reach_m)\n")
    out = subprocess.run([sys.executable, "-c", code], cwd=ROOT, capture_output=True,
                         text=True, timeout=120)
    assert out.returncode == 0, out.stderr
    assert out.stdout.split() == ["False", "['crate']", "[]", "0.35"]


CRATE_TASK = """\
csgc: 1
robot: hrp2box
objects:
  crate:
    kind: crate
    pose: {xyz: [0.8, 0.0, 0.0]}
    bar_height_m: BAR
  spare:
    kind: crate
    pose: {xyz: [0.8, 2.0, 0.0]}
    bar_height_m: 0.1
tasks:
  - name: push-crate
    object: crate
    primitives: [{type: push-pull, arms: dual}]
    objective: {move_by: {xyz: [0.5, 0.0, 0.0]}}
"""


def _crate_model():
    """A ``crate`` task-file model defined here, outside csgc/spec/models.py."""
    from typing import ClassVar, Literal

    from pydantic import Field

    from csgc.spec.models import KindRange, ObjectBase, ObjectSimBase

    class CrateSim(ObjectSimBase):
        mass_kg: float = 8.0

    class Crate(ObjectBase):
        kind: Literal["crate"]
        bar_height_m: float = 0.9
        sim: CrateSim = Field(default_factory=CrateSim)
        envelope: ClassVar[tuple[KindRange, ...]] = (
            KindRange(("sim", "mass_kg"), 5.0, 10.0, "the test"),)

    return Crate


def test_a_plugin_kinds_envelope_check_is_called_without_a_change_to_envelope_py():
    from csgc.compiler import CompileContext
    from csgc.spec.envelope import check_envelope
    from csgc.spec.models import Task, TaskFile
    from csgc.spec.yaml_source import parse_task_document

    seen = []

    def crate_envelope(o):
        seen.append(o.name)
        o.robot_range("two_hand_height_m", o.z + o.obj.bar_height_m,
                      o.base + ("bar_height_m",), f"'{o.name}': the bar's height")

    crate = _crate_model()
    object_kinds.register(object_kinds.ObjectKindBundle(
        name="crate", spec_model=crate, envelope_check=crate_envelope))
    robot = CompileContext.default().robot_envelope("hrp2box")
    try:
        def findings(bar):
            doc = parse_task_document(CRATE_TASK.replace("BAR", str(bar)), "crate.yaml")
            model = TaskFile.model_construct(
                robot="hrp2box",
                objects={n: crate.model_validate(o) for n, o in doc.data["objects"].items()},
                tasks=[Task.model_validate(t) for t in doc.data["tasks"]])
            return check_envelope(model, doc.source_map, robot)

        assert findings(0.95) == [] and seen == ["crate"]  # 'spare' is scenery
        (e,) = findings(0.3)
        assert (e.level, e.file, e.line, e.yaml_path) == (
            "error", "crate.yaml", 7, "objects.crate.bar_height_m")
        assert e.message.startswith("'crate': the bar's height is 0.3 m, beyond what the "
                                    "robot can do")
        assert "two_hand_height_m in robots/hrp2box/robot.yaml envelope" in e.hint
    finally:
        object_kinds.unregister("crate")
    text = (ROOT / "csgc" / "spec" / "envelope.py").read_text()
    assert "crate" not in text  # and no kind's name is written in envelope.py:
    assert not re.search("|".join(f"[\"']{k}[\"']" for k in BUILT_IN), text)


def test_every_built_in_kind_has_an_envelope_check():
    for name in BUILT_IN:
        assert callable(object_kinds.get(name).envelope_check_function()), name
    assert object_kinds.ObjectKindBundle(name="x").envelope_check_function() is None

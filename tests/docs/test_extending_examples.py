"""The worked examples of docs/extending.md, run as written (no physics, a few seconds).

Every Python block of docs/extending.md is one region of this file between
``# --8<-- [start:NAME]`` and ``# --8<-- [end:NAME]`` (dedented), and every region is a
block of the doc; the YAML constants below are YAML blocks of the doc. So the doc shows
exactly the code these tests run. The examples register into the process-wide
registries the way the doc says; the ``registries`` fixture undoes that after each test,
since the registries have no way to unregister (see the doc's "weak spots").
"""

from __future__ import annotations

import re
import shutil
import textwrap
from pathlib import Path
from types import SimpleNamespace

import numpy as np
import pytest

from csgc.compiler import compile_file
from csgc.paths import PROJECT_ROOT, primitives_dir
from csgc.spec import SpecError
from csgc.strategies.base import ManipulationStrategy

DOC = PROJECT_ROOT / "docs" / "extending.md"
HANDS = ("left_hand", "right_hand")

SLIDE_YAML = """\
name: slide
description: >-
  Slide an object that keeps face contact with its support (a drawer, a crate on the
  floor): reach, grasp, hold it while its strategy works on it, release.
states: [sep1, dbl-f, sep2]
arms: [single, dual]
"""

TASK_YAML = """\
csgc: 1
robot: hrp2box
objects:
  cart:
    kind: cart
    pose: {xyz: [1.0, 0.0, 0.0], yaw_deg: 0}
tasks:
  - name: slide-cart
    object: cart
    primitives:
      - {type: slide, arms: dual}
    objective:
      move_by: {xyz: [-0.2, 0.0, 0.0]}
"""


# ------------------------------------------------------------------ isolation
@pytest.fixture
def registries(monkeypatch):
    """Copies of the three process-wide registries for the test; the originals come back
    afterwards (registrations made by an example do not leak into other tests)."""
    from csgc import object_kinds
    from csgc.estimators import registry as estimator_registry
    from csgc.strategies import REGISTRY

    monkeypatch.setattr(estimator_registry, "_REGISTRY", dict(estimator_registry._REGISTRY))
    monkeypatch.setattr(object_kinds, "_KINDS", dict(object_kinds._KINDS))
    monkeypatch.setattr(REGISTRY, "_by_name", dict(REGISTRY._by_name))


@pytest.fixture
def slide_library(tmp_path, monkeypatch):
    """A primitive folder holding the bundled primitives and ``slide.yaml``, named by
    ``CSGC_PRIMITIVES_PATH`` (which replaces the bundled folder, so it copies it)."""
    folder = tmp_path / "primitives"
    shutil.copytree(primitives_dir(), folder)
    (folder / "slide.yaml").write_text(SLIDE_YAML)
    monkeypatch.setenv("CSGC_PRIMITIVES_PATH", str(folder))
    task = tmp_path / "slide-cart.yaml"
    task.write_text(TASK_YAML)
    return task


# ------------------------------------------------------------------ the examples
@pytest.fixture
def example_estimator(registries):
    # --8<-- [start:estimator]
    from typing import Any

    from csgc.estimators import Estimator, register
    from csgc.estimators.base import as_hand_array, unit


    @register("pull_force")
    class PullForceEstimator(Estimator):
        """Mean force (N) the hands apply to the object along ``axis_world``.

        ``update(t, f_world_on_object)``: time (s) and each hand's force on the object,
        shape (k, 3), N, world frame (the convention of csgc.estimators.base). Ready after
        ``min_samples`` updates.
        """

        provides = ("pull_force_n",)

        def __init__(self, axis_world=(-1.0, 0.0, 0.0), min_samples: int = 50) -> None:
            super().__init__()
            self.axis = unit(axis_world, "axis_world")
            self.min_samples = int(min_samples)
            self.reset()

        def reset(self) -> None:
            super().reset()
            self._sum, self._n = 0.0, 0

        def update(self, t: float, f_world_on_object) -> None:
            self._advance_time(t)  # refuses time going backwards
            f = as_hand_array(f_world_on_object, (3,), "f_world_on_object")
            self._sum += float(f.sum(axis=0) @ self.axis)
            self._n += 1

        @property
        def ready(self) -> bool:
            return self._n >= self.min_samples

        def estimate(self) -> dict[str, Any]:
            return {"pull_force_n": self._sum / self._n if self._n else None}
    # --8<-- [end:estimator]
    return PullForceEstimator


@pytest.fixture
def example_strategy(example_estimator):
    # --8<-- [start:strategy]
    import math

    from csgc.estimators import GraspStateEstimator
    from csgc.strategies import ManipulationStrategy, PhasePattern, register_strategy
    from csgc.strategies import motion


    @register_strategy
    class Slide(ManipulationStrategy):
        """dbl-f-manip of the slide primitive: hold the object where it is and measure
        the force the hands pull it with (along the object's -x)."""

        name = "slide"
        family = "push"
        description = "hold the object still and measure the pull force"
        serves = (PhasePattern("dbl-f-manip", primitive="slide"),)
        outcomes = frozenset({"done", "contact-lost"})
        estimators = ("pull_force",)
        implemented = True

        def enter(self, ctx) -> None:
            self.hands = motion.hands_of(ctx)
            # Motion Generator: every hand stays where it is measured now.
            motion.set_hand_targets(ctx, {h: motion.measured_hand(ctx, h) for h in self.hands})
            yaw = ctx.beliefs[ctx.object_name].yaw
            pull = (-math.cos(yaw), -math.sin(yaw), 0.0)
            # Manip. Info: the task's estimator (created on first use, kept across phases).
            self.force = ctx.estimator("pull_force", axis_world=pull, min_samples=50)
            self.force.reset()
            self.grasp = {h: GraspStateEstimator.for_hand(ctx.robot.grasp_references, h)
                          for h in self.hands}

        def tick(self, ctx) -> str | None:
            # Transition Condition: a hand whose fingers left the handle is the err state.
            for h in self.hands:
                label, _ = self.grasp[h].classify(ctx.frame.hand_q[h])
                if label != "success":
                    ctx.memory.release_reason = "contact-lost"  # retreat: retry, not done
                    return "contact-lost"
            # The F/T sensors read the object's force on the hands: the hands' force on
            # the object is its opposite.
            self.force.update(ctx.t, [-motion.hand_force_world(ctx, h) for h in self.hands])
            if self.force.ready:
                ctx.publish(**self.force.estimate())
                return "done"
            return None
    # --8<-- [end:strategy]
    return Slide


@pytest.fixture
def crate_model():
    from pydantic import Field
    from typing import Literal

    from csgc.spec.models import NonNegativeFloat, ObjectBase, ObjectSimBase, PositiveFloat, Vec3

    # --8<-- [start:spec-model]
    class CrateSim(ObjectSimBase):
        """Crate ground truth (simulator only)."""

        mass_kg: PositiveFloat = 8.0
        friction: NonNegativeFloat = 0.5
        """Coulomb friction coefficient between crate and floor."""


    class Crate(ObjectBase):
        """A box with a push bar across its -x face. Frame: footprint centre, +x = away
        from the bar."""

        kind: Literal["crate"]
        size_m: Vec3 = (0.5, 0.6, 0.7)
        """Bounding box [x, y, z] of the box (m)."""
        bar_height_m: PositiveFloat = 0.9
        """Height of the bar's axis above the floor (m)."""
        sim: CrateSim = Field(default_factory=CrateSim)
    # --8<-- [end:spec-model]
    return Crate


@pytest.fixture
def example_kind(registries, crate_model):
    Crate = crate_model
    # --8<-- [start:sim-kind]
    import math
    from dataclasses import dataclass
    from typing import Any

    import mujoco

    from csgc.sim.objects.base import (
        BuiltObject, Handle, ObjectKind, add_box, add_cylinder, body_pose_xyz_yaw,
        box_inertia, grasp_frame_quat, yaw_quat,
    )

    CRATE_BAR_STANDOFF_M = 0.05  # the bar's axis, behind the box's -x face (m)
    CRATE_GRIP_Y_M = 0.15  # each hand's grip point, off the centre line (m)
    CRATE_BAR_DIAMETER_M = 0.032  # the robot's reference handle (robot.yaml)


    @dataclass(frozen=True)
    class CrateParams:
        xyz: tuple[float, float, float]
        yaw_deg: float
        size_m: tuple[float, float, float]
        bar_height_m: float
        mass_kg: float
        friction: float


    class CrateKind(ObjectKind):
        """The ``crate`` kind: one free body, a box and its bar."""

        kind = "crate"

        def params_from_spec(self, name: str, obj: Any) -> CrateParams:
            return CrateParams(tuple(obj.pose.xyz), obj.pose.yaw_deg, tuple(obj.size_m),
                               obj.bar_height_m, obj.sim.mass_kg, obj.sim.friction)

        def build(self, spec: mujoco.MjSpec, name: str, p: CrateParams) -> BuiltObject:
            hx, hy, hz = (v / 2 for v in p.size_m)
            body = spec.worldbody.add_body(
                name=name, pos=list(p.xyz), quat=yaw_quat(math.radians(p.yaw_deg)),
                explicitinertial=True, mass=p.mass_kg, ipos=[0.0, 0.0, hz],
                inertia=box_inertia(p.mass_kg, (hx, hy, hz)))
            body.add_freejoint(name=f"{name}/free")
            add_box(body, f"{name}/box", (hx, hy, hz), (0.0, 0.0, hz),
                    friction=[p.friction, 0.005, 0.0001])
            x_bar = -hx - CRATE_BAR_STANDOFF_M
            bar = add_cylinder(body, f"{name}/bar", CRATE_BAR_DIAMETER_M / 2, hy,
                               (x_bar, 0.0, p.bar_height_m), "y")
            handles = {}
            for side, sy in (("left", 1.0), ("right", -1.0)):
                site = body.add_site(name=f"{name}/grip_{side}",
                                     pos=[x_bar, sy * CRATE_GRIP_Y_M, p.bar_height_m],
                                     quat=grasp_frame_quat((1, 0, 0), (0, 1, 0)),
                                     size=[0.01, 0.01, 0.01])
                handles[side] = Handle(side, (bar.name,), site.name, CRATE_BAR_DIAMETER_M)
            return BuiltObject(name=name, kind=self.kind, root_body=name, bodies=(name,),
                               handles=handles, joints=(f"{name}/free",), params=p)

        def truth(self, model: mujoco.MjModel, data: mujoco.MjData,
                  built: BuiltObject) -> dict:
            bid = model.body(built.root_body).id
            return {"mass_kg": float(model.body_mass[bid]),
                    "friction": float(built.params.friction),
                    "pose_xyz_yaw": body_pose_xyz_yaw(data, bid)}
    # --8<-- [end:sim-kind]

    # --8<-- [start:behaviour]
    from csgc.strategies.geometry import make_T, rotation_from_axes
    from csgc.strategies.kinds.base import ObjectBehaviour

    CRATE_BAR_STANDOFF_M = 0.05  # as the simulator's crate (the robot's model of it)
    CRATE_GRIP_Y_M = 0.15


    class CrateBehaviour(ObjectBehaviour):
        kind = "crate"
        reach_m = 0.40

        def T_object_grasp(self, model, handle, hinge_rad=0.0):
            """The grip on the bar, left or right of the centre line (object frame):
            x approach (the crate's +x), y along the bar, z up."""
            y = CRATE_GRIP_Y_M if handle == "left" else -CRATE_GRIP_Y_M
            x_bar = -model["size_m"][0] / 2 - CRATE_BAR_STANDOFF_M
            return make_T(rotation_from_axes([1, 0, 0], [0, 1, 0]),
                          [x_bar, y, model["bar_height_m"]])
    # --8<-- [end:behaviour]

    # --8<-- [start:bundle]
    from csgc import object_kinds


    def crate_envelope(o):
        """The bar's height (m, world) against the robot's two-hand height range."""
        if "dual" in o.arms:
            o.robot_range("two_hand_height_m", o.z + o.obj.bar_height_m,
                          o.base + ("bar_height_m",), f"'{o.name}': the bar's height")


    object_kinds.register(object_kinds.ObjectKindBundle(
        name="crate",
        spec_model=Crate,
        sim_builder=CrateKind,
        behaviour=CrateBehaviour,
        truth_keys=frozenset({"mass_kg", "friction", "pose_xyz_yaw"}),
        envelope_check=crate_envelope,
    ))
    # --8<-- [end:bundle]
    return CrateKind, CrateBehaviour


# ------------------------------------------------------------------ the doc is the code
def _regions(text: str) -> dict[str, str]:
    pattern = re.compile(r"^[ ]*# --8<-- \[start:([\w-]+)\]\n(.*?)^[ ]*# --8<-- \[end:\1\]\n",
                         re.MULTILINE | re.DOTALL)
    return {m.group(1): textwrap.dedent(m.group(2)) for m in pattern.finditer(text)}


def _blocks(text: str, lang: str) -> list[str]:
    return re.findall(rf"^```{lang}\n(.*?)^```$", text, flags=re.MULTILINE | re.DOTALL)


def test_the_doc_shows_the_tested_code_verbatim():
    doc = DOC.read_text()
    regions = _regions(Path(__file__).read_text())
    assert set(regions) == {"estimator", "strategy", "spec-model", "sim-kind", "behaviour",
                            "bundle"}
    python = _blocks(doc, "python")
    for name, code in regions.items():
        assert code in python, f"docs/extending.md lacks the '{name}' example as written here"
    untested = [b.splitlines()[0] for b in python if b not in regions.values()]
    assert untested == [], f"Python blocks of the doc that no test runs: {untested}"
    yaml_blocks = _blocks(doc, "yaml")
    assert SLIDE_YAML in yaml_blocks and TASK_YAML in yaml_blocks


def test_the_doc_is_linked_from_the_readme_and_the_architecture():
    assert "docs/extending.md" in (PROJECT_ROOT / "README.md").read_text()
    assert "(extending.md)" in (PROJECT_ROOT / "docs" / "architecture.md").read_text()


# ------------------------------------------------------------------ estimator
def test_estimator_is_found_by_name_and_estimates(example_estimator):
    from csgc import estimators

    assert "pull_force" in estimators.names()
    assert estimators.get("pull_force") is example_estimator
    est = estimators.create("pull_force", axis_world=(-2.0, 0.0, 0.0), min_samples=3)
    for i in range(3):
        assert not est.ready
        est.update(0.1 * i, [[-6.0, 1.0, 0.0], [-4.0, -1.0, 0.0]])  # two hands, N
    assert est.ready and est.estimate() == {"pull_force_n": pytest.approx(10.0)}
    with pytest.raises(estimators.EstimatorInputError, match="backwards"):
        est.update(0.0, [-1.0, 0.0, 0.0])
    est.reset()
    assert not est.ready and est.estimate() == {"pull_force_n": None}
    with pytest.raises(ValueError, match="already registered"):
        estimators.register("pull_force")(example_estimator)


# ------------------------------------------------------------------ primitive + strategy
def test_a_new_primitive_compiles_only_once_a_strategy_serves_its_steady_phase(
        registries, slide_library):
    from csgc.graph.primitives import PrimitiveLibrary

    assert "slide" in PrimitiveLibrary.load().names()
    with pytest.raises(SpecError) as err:
        compile_file(slide_library)
    messages = [d.message for d in err.value.diagnostics]
    assert len(messages) == 1 and "no strategy serves phase 'dbl-f-manip'" in messages[0]


class _Scripted(ManipulationStrategy):
    """Stands in for a built-in strategy whose phase needs physics: answers ``outcome``."""

    def __init__(self, outcome: str) -> None:
        self.outcome = outcome

    def enter(self, ctx) -> None:
        pass

    def tick(self, ctx) -> str:
        return self.outcome


class _ControllerDouble:
    """What the controller's port (csgc.control.port) reads for the example strategy:
    ``inputs``/``set_inputs``, ``frames`` and ``sensor_frames`` (robot.yaml frame names)
    and the last state estimate ``estimated.frames`` (4x4 poses, odometry world)."""

    def __init__(self) -> None:
        from csgc.control.inputs import ControllerInputs

        self.inputs = ControllerInputs()
        self.frames = {h: h for h in HANDS}
        self.sensor_frames = {h: h.replace("_hand", "_wrist_ft") for h in HANDS}
        poses = {f"{s}_hand": (0.55, 0.2 * (1 if s == "left" else -1)) for s in ("left", "right")}
        frames = {}
        for h, (x, y) in poses.items():
            T = np.eye(4)
            T[:3, 3] = (x, y, 0.9)
            frames[self.frames[h]] = frames[self.sensor_frames[h]] = T
        self.estimated = SimpleNamespace(frames=frames)

    def set_inputs(self, inputs) -> None:
        self.inputs = inputs


def _run_task(plan, fingers_rad: float):
    """Trace the task's graph with the real ``slide`` strategy on dbl-f-manip and scripted
    doubles elsewhere; the hands pull 5 N each along -x (sensor frames = world)."""
    from csgc.control.port import ControllerPort
    from csgc.robots import load_robot
    from csgc.runtime.context import PhaseContext
    from csgc.runtime.executor import TaskExecutor
    from csgc.strategies import REGISTRY
    from csgc.strategies.kinds import ObjectBelief

    task = plan.task("slide-cart")
    events = []
    ctx = PhaseContext(task=task, robot=load_robot(plan.robot),
                       port=ControllerPort(_ControllerDouble()),
                       objects=dict(plan.objects), objective=None,
                       emit=lambda t, type_, **f: events.append((t, type_, f)))
    ctx.beliefs = {n: ObjectBelief.from_model(m) for n, m in plan.objects.items()}
    ctx.frame = SimpleNamespace(
        hand_q={h: np.array([fingers_rad, fingers_rad]) for h in HANDS},
        wrench={h: np.array([5.0, 0.0, 0.0, 0.0, 0.0, 0.0]) for h in HANDS})
    scripted = {"reach": "done", "grasp": "contact", "release": "released", "retreat": "done"}

    def make(phase):  # as the runner does for every phase: REGISTRY.get(phase.strategy)()
        if phase.strategy == "slide":
            return REGISTRY.get(phase.strategy)()
        return _Scripted(scripted[phase.strategy])

    executor = TaskExecutor(task, make, ctx, ctx.emit)
    executor.start(0.0)
    t = 0.0
    while executor.result is None and t < 2.0:
        t += 0.002
        ctx.t = t
        executor.tick(t)
    return executor.result, ctx, events


def test_the_strategy_is_bound_to_the_new_primitive_and_runs(example_strategy, slide_library):
    from csgc.strategies.registry import strategy_table

    plan = compile_file(slide_library)
    phase = plan.task("slide-cart").phase("dbl-f-manip")
    assert (phase.strategy, phase.estimators) == ("slide", ("pull_force",))
    assert phase.outcomes == ("contact-lost", "done")
    assert "slide" in [row["name"] for row in strategy_table()]  # `csgc strategies`

    result, ctx, events = _run_task(plan, fingers_rad=0.4572)  # robot.yaml's success
    assert result.success, result.reason
    assert [(r.phase, r.outcome) for r in result.phases][2] == ("dbl-f-manip", "done")
    assert ctx.estimates["pull_force_n"] == pytest.approx(10.0)
    assert type(ctx.estimators["pull_force"]).__name__ == "PullForceEstimator"
    published = [f for _, type_, f in events if type_ == "estimate"]
    assert published == [{"task": "slide-cart", "phase": "dbl-f-manip",
                          "pull_force_n": pytest.approx(10.0)}]
    held = ctx.port.inputs.hand_targets
    assert set(held) == set(HANDS) and np.allclose(held["left_hand"].T[:3, 3], (0.55, 0.2, 0.9))


def test_the_strategy_reports_contact_lost_and_the_graph_recovers(example_strategy,
                                                                 slide_library):
    plan = compile_file(slide_library)
    result, ctx, _ = _run_task(plan, fingers_rad=1.2)  # closed on air: fail1
    outcomes = [(r.phase, r.outcome) for r in result.phases]
    assert outcomes[2] == ("dbl-f-manip", "contact-lost")
    assert outcomes[3][0] == "dbl-f->sep2"  # the recovery arc: release, then reach again
    assert "pull_force_n" not in ctx.estimates
    assert ctx.memory.release_reason == "contact-lost"  # what the real retreat reads


# ------------------------------------------------------------------ object kind
CRATE = {"kind": "crate", "pose": {"xyz": [1.2, 0.3, 0.0], "yaw_deg": 30.0},
         "sim": {"mass_kg": 9.5}}


def test_the_task_file_schema_refuses_a_kind_outside_models_py(tmp_path):
    from csgc.spec.loader import load_task_file

    f = tmp_path / "crate.yaml"
    f.write_text(TASK_YAML.replace("kind: cart", "kind: crate"))
    with pytest.raises(SpecError) as err:
        load_task_file(f)
    text = " ".join(d.message + " " + (d.hint or "") for d in err.value.diagnostics)
    assert "crate" in text and "cart" in text  # the known kinds are named


def test_the_crate_is_built_registered_and_its_grasps_meet_its_handles(crate_model,
                                                                     example_kind):
    import mujoco

    from csgc.sim.objects import known_object_kinds, object_kind
    from csgc.sim.world import build_world
    from csgc.spec.placement import object_solid
    from csgc.strategies.kinds import ObjectBehaviour, ObjectBelief, behaviour_for

    kind_cls, behaviour_cls = example_kind
    crate = crate_model.model_validate(CRATE)
    assert "crate" in known_object_kinds() and isinstance(object_kind("crate"), kind_cls)
    world = build_world({"crate": crate}, None)
    truth = world.truth()["crate"]
    assert truth["mass_kg"] == pytest.approx(9.5) and truth["friction"] == 0.5
    assert truth["pose_xyz_yaw"] == pytest.approx([1.2, 0.3, 0.0, 30.0], abs=1e-9)

    model = crate.known_model()
    assert "sim" not in model
    behaviour = behaviour_for("crate")
    assert isinstance(behaviour, behaviour_cls)
    belief = ObjectBelief.from_model(model)
    grasps = behaviour.grasp_frames(model, belief, HANDS)
    for hand, side in (("left_hand", "left"), ("right_hand", "right")):
        sid = mujoco.mj_name2id(world.model, mujoco.mjtObj.mjOBJ_SITE,
                                world.objects["crate"].handles[side].site)
        assert np.allclose(grasps[hand][:3, 3], world.data.site_xpos[sid], atol=1e-9)
        assert np.allclose(grasps[hand][:3, :3], world.data.site_xmat[sid].reshape(3, 3),
                           atol=1e-9)
    x, y, yaw = behaviour.stance(model, belief, HANDS)  # reach_m behind the bar, facing it
    mid = (grasps["left_hand"][:3, 3] + grasps["right_hand"][:3, 3]) / 2
    assert yaw == pytest.approx(np.radians(30.0))
    assert np.hypot(mid[0] - x, mid[1] - y) == pytest.approx(behaviour_cls.reach_m)

    # no branch on kind names anywhere: a behaviour without grasp frames says so, and a
    # kind without a solid is left out of the placement checks
    with pytest.raises(NotImplementedError, match="object kind 'crate' defines no grasp"):
        type("Bare", (ObjectBehaviour,), {"kind": "crate"})().grasp_frames(model, belief, HANDS)
    assert object_solid("crate", crate) is None
    from csgc.sim.truth import truth_keys

    assert set(truth) == truth_keys("crate")

    # csgc validate's envelope check calls the bundle's envelope_check: a bar too low
    from csgc.compiler import CompileContext
    from csgc.spec.envelope import check_envelope
    from csgc.spec.models import Task, TaskFile
    from csgc.spec.yaml_source import SourceMap

    task = Task.model_validate({"name": "push", "object": "crate",
                                "primitives": [{"type": "push-pull", "arms": "dual"}],
                                "objective": {"move_by": {"xyz": [0.5, 0.0, 0.0]}}})
    low = crate.model_copy(update={"bar_height_m": 0.3})
    plan = TaskFile.model_construct(robot="hrp2box", objects={"crate": low}, tasks=[task])
    (err,) = check_envelope(plan, SourceMap("crate.yaml"),
                            CompileContext.default().robot_envelope("hrp2box"))
    assert err.level == "error" and err.message.startswith("'crate': the bar's height is 0.3")


# ------------------------------------------------------------------ robot
def test_a_robot_folder_on_csgc_robots_path_validates(tmp_path, monkeypatch):
    from typer.testing import CliRunner

    from csgc.cli import app
    from csgc.robots import RobotDescriptionError, list_robots, load_robot

    robots = tmp_path / "robots"
    shutil.copytree(PROJECT_ROOT / "robots" / "hrp2box", robots / "hrp2box-soft")
    yaml_path = robots / "hrp2box-soft" / "robot.yaml"
    text = yaml_path.read_text().replace("name: hrp2box", "name: hrp2box-soft")
    yaml_path.write_text(text.replace("kp: 600.0", "kp: 400.0"))  # softer arms
    task = tmp_path / "soft.yaml"
    task.write_text(TASK_YAML.replace("robot: hrp2box", "robot: hrp2box-soft")
                    .replace("type: slide", "type: push-pull"))

    monkeypatch.setenv("CSGC_ROBOTS_PATH", str(robots))
    assert list_robots() == ["hrp2box-soft"]  # the variable replaces robots/
    assert load_robot("hrp2box-soft").gains_for("left_elbow").kp == 400.0
    result = CliRunner().invoke(app, ["validate", str(task)])
    assert result.exit_code == 0, result.output

    yaml_path.write_text(text.replace("    fail2: [0.2939, 0.2939]\n", "", 1))
    with pytest.raises(RobotDescriptionError, match="missing 'fail2'"):
        load_robot("hrp2box-soft")

"""The compiler: a validated task file + the primitive library -> a frozen :class:`Plan`.

For every task it builds the Contact States Graph from the task's primitives (ordered by
priority), binds a Manipulation Strategy from the registry to every phase, and checks
statically:

- every phase has exactly one strategy that serves it;
- every arc's outcome label is an outcome its phase's strategy can return;
- every phase is reachable from ``start`` and ``final`` is reachable from every phase;
- every fault names a phase the task's graph has (and a grasp-slip, one of its hands).

All problems of a file are reported together as :class:`~csgc.spec.diagnostics.Diagnostic`
located in the task file (file:line:col), raised as one
:class:`~csgc.spec.diagnostics.SpecError`. Imports nothing heavy (no MuJoCo, no PlaCo).
"""

from __future__ import annotations

import contextlib
import dataclasses
import difflib
import gc
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Sequence

import networkx as nx

from csgc.graph.generate import PrimitiveRequest, build_csg
from csgc.graph.primitives import PrimitiveLibrary
from csgc.plan import ArcPlan, PhasePlan, Plan, SimulationSetup, TaskPlan
from csgc.spec.diagnostics import Diagnostic, SpecError
from csgc.spec.loader import LoadedTaskFile, load_task_file
from csgc.spec.yaml_source import YamlLimits
from csgc.spec.envelope import Range, RobotEnvelope, check_envelope
from csgc.spec.placement import StartFootprint, check_placement
from csgc.spec.references import check_references
from csgc.strategies import REGISTRY, StrategyRegistry, StrategyRegistryError

_BOUND_KINDS = ("steady", "transition")


@dataclass
class CompileContext:
    """What the compiler compiles against (defaults: the bundled library, all strategies)."""

    library: PrimitiveLibrary
    registry: StrategyRegistry
    known_robots: Sequence[str]
    yaml_limits: YamlLimits = YamlLimits()
    _footprints: dict = dataclasses.field(default_factory=dict, repr=False)
    _envelopes: dict = dataclasses.field(default_factory=dict, repr=False)

    def start_footprint(self, robot: str) -> StartFootprint | None:
        """The robot's start footprint (robot.yaml ``start_footprint``), cached per name;
        None for an unknown robot, an unreadable robot.yaml or one without it."""
        if robot not in self._footprints:
            from csgc.robots import RobotDescriptionError, load_robot

            found = None
            if robot in self.known_robots:
                try:
                    desc = load_robot(robot)
                except RobotDescriptionError:
                    desc = None
                fp = desc.start_footprint if desc is not None else None
                if fp is not None:
                    found = StartFootprint(tuple(fp.x_m), tuple(fp.y_m), fp.height_m,
                                           f"robots/{robot}/robot.yaml start_footprint")
            self._footprints[robot] = found
        return self._footprints[robot]

    def robot_envelope(self, robot: str) -> RobotEnvelope | None:
        """The robot's envelope (robot.yaml ``envelope``), cached per name; None for an
        unknown robot, an unreadable robot.yaml or one without it."""
        if robot not in self._envelopes:
            from csgc.robots import RobotDescriptionError, load_robot

            found = None
            if robot in self.known_robots:
                try:
                    env = load_robot(robot).envelope
                except RobotDescriptionError:
                    env = None
                if env is not None:
                    ranges = {name: Range(tuple(r.supported), tuple(r.limit))
                              for name, r in env}
                    found = RobotEnvelope(ranges, f"robots/{robot}/robot.yaml envelope")
            self._envelopes[robot] = found
        return self._envelopes[robot]

    @classmethod
    def default(cls) -> "CompileContext":
        from csgc.paths import primitives_dir
        from csgc.robots import list_robots

        return cls(PrimitiveLibrary.load(primitives_dir()), REGISTRY, list_robots())


def load_checked(path: str | Path, overrides: Sequence[str] = (),
                 ctx: CompileContext | None = None) -> LoadedTaskFile:
    """Load a task file and check its references (robot, primitives, arms), where its
    objects start (no overlaps with each other, the robot's start pose or a wall) and
    its values against the envelope (``csgc.spec.envelope``). Errors raise SpecError
    (with the warnings); the envelope's warnings come back in ``envelope_warnings``."""
    ctx = ctx or CompileContext.default()
    loaded = load_task_file(path, overrides, limits=ctx.yaml_limits)
    diags = check_references(loaded, ctx.library.allowed_arms(), ctx.known_robots)
    diags += check_placement(loaded.model, loaded.source_map,
                             ctx.start_footprint(loaded.model.robot))
    diags += check_envelope(loaded.model, loaded.source_map,
                            ctx.robot_envelope(loaded.model.robot))
    if any(d.level == "error" for d in diags):
        raise SpecError(diags)
    return dataclasses.replace(loaded, envelope_warnings=tuple(
        d for d in diags if d.level == "warning"))


def compile_file(path: str | Path, overrides: Sequence[str] = (),
                 ctx: CompileContext | None = None) -> Plan:
    """Load, validate and compile ``path``; raises SpecError with every problem found."""
    return compile_file_warned(path, overrides, ctx)[0]


def compile_file_warned(path: str | Path, overrides: Sequence[str] = (),
                        ctx: CompileContext | None = None) -> tuple[Plan, list[Diagnostic]]:
    """:func:`compile_file`, also returning the warnings the user should see (values
    outside the envelope, ``csgc.spec.envelope``); raises SpecError on any error."""
    ctx = ctx or CompileContext.default()
    with _cyclic_gc_paused():
        loaded = load_checked(path, overrides, ctx)
        return compile_loaded(loaded, ctx), list(loaded.envelope_warnings)


@contextlib.contextmanager
def _cyclic_gc_paused():
    """Pause Python's cyclic garbage collector while compiling.

    Compiling builds many small acyclic containers (YAML nodes, pydantic models, graph
    dicts) that stay alive until the Plan is built; the collector's repeated scans of
    them made compile time grow faster than the file (13x time for 10x tasks, measured
    with bench/compile_scaling.py). Reference counting still frees everything; the
    collector is restored on exit.
    """
    was_enabled = gc.isenabled()
    gc.disable()
    try:
        yield
    finally:
        if was_enabled:
            gc.enable()


def compile_loaded(loaded: LoadedTaskFile, ctx: CompileContext) -> Plan:
    """Compile an already validated task file."""
    model = loaded.model
    diags: list[Diagnostic] = []
    tasks: list[TaskPlan] = []
    resolved: dict = {}
    for ti, task in enumerate(model.tasks):
        requests = _requests(task)
        graph = build_csg(task.name, requests, ctx.library)
        where = ("tasks", ti, "primitives")
        phases = _bind(loaded, graph, ctx.registry, where, diags, resolved)
        diags.extend(_check_arcs(loaded, graph, phases, where))
        diags.extend(_check_connectivity(loaded, graph, where))
        arcs = tuple(
            ArcPlan(source=u, target=v, outcome=data["outcome"])
            for u, v, data in sorted(graph.edges(data=True), key=_edge_order)
        )
        tasks.append(TaskPlan(
            name=task.name,
            object=task.object,
            primitives=tuple(dataclasses.asdict(r) for r in requests),
            objective=task.objective.model_dump(mode="json", exclude_none=True),
            phases=tuple(phases[n] for n in graph.nodes),
            arcs=arcs,
        ))
    diags.extend(_check_faults(loaded, {t.name: t for t in tasks}))
    if any(d.level == "error" for d in diags):
        raise SpecError(diags)
    return Plan(
        source=str(loaded.path),
        robot=model.robot,
        objects={name: _known(obj) for name, obj in model.objects.items()},
        tasks=tuple(tasks),
        simulation=SimulationSetup(
            objects_truth={name: _truth(obj) for name, obj in model.objects.items()},
            faults=tuple(f.model_dump(mode="json", exclude_none=True) for f in model.faults),
        ),
        settings=_settings(model),
    )


def _requests(task: Any) -> list[PrimitiveRequest]:
    """The task's primitives as graph requests, in the order they are tried."""
    return [
        PrimitiveRequest(type=p.type, arms=p.arms, hand=p.hand,
                         priority=p.priority if p.priority is not None else i + 1)
        for i, p in enumerate(task.ordered_primitives())
    ]


def _bind(loaded: LoadedTaskFile, graph: nx.MultiDiGraph, registry: StrategyRegistry,
          where: tuple, diags: list[Diagnostic], resolved: dict) -> dict[str, PhasePlan]:
    """PhasePlans with their strategies; ``resolved`` caches resolution across tasks by
    the attributes phase patterns read (key, primitive, role)."""
    phases: dict[str, PhasePlan] = {}
    for name, attrs in graph.nodes(data=True):
        node = {**attrs, "name": name}
        strategy = None
        if node.get("kind") in _BOUND_KINDS:
            cache_key = (node.get("key"), node.get("primitive"), node.get("role"))
            try:
                strategy = resolved.get(cache_key) or registry.resolve(node)
                resolved[cache_key] = strategy
            except StrategyRegistryError as exc:
                diags.append(_diag(loaded, where, str(exc),
                                   "add a strategy serving this phase (see `csgc strategies`)"))
        phases[name] = PhasePlan(
            name=name,
            kind=node["kind"],
            key=node.get("key"),
            states=tuple(node.get("states") or ()),
            role=node.get("role"),
            primitive=node.get("primitive"),
            primitive_index=node.get("primitive_index"),
            arms=node.get("arms"),
            hand=node.get("hand"),
            strategy=strategy.name if strategy else None,
            estimators=tuple(strategy.estimators) if strategy else (),
            outcomes=tuple(sorted(strategy.outcomes)) if strategy else (),
        )
    return phases


def _check_arcs(loaded: LoadedTaskFile, graph: nx.MultiDiGraph,
                phases: dict[str, PhasePlan], where: tuple) -> list[Diagnostic]:
    diags = []
    for u, v, data in graph.edges(data=True):
        phase = phases[u]
        if phase.kind not in _BOUND_KINDS or phase.strategy is None:
            continue
        if data["outcome"] not in phase.outcomes:
            diags.append(_diag(
                loaded, where,
                f"arc '{u}' --{data['outcome']}--> '{v}' cannot be taken: strategy "
                f"'{phase.strategy}' of phase '{u}' never returns '{data['outcome']}' "
                f"(its outcomes: {', '.join(phase.outcomes)})",
                "declare the outcome on the strategy or bind another strategy",
            ))
    return diags


def _check_connectivity(loaded: LoadedTaskFile, graph: nx.MultiDiGraph,
                        where: tuple) -> list[Diagnostic]:
    diags = []
    nodes = set(graph.nodes)
    unreachable = nodes - nx.descendants(graph, "start") - {"start"}
    for n in sorted(unreachable):
        diags.append(_diag(loaded, where, f"phase '{n}' is not reachable from 'start'",
                           "a primitive file or heuristic leaves this phase without an entry arc"))
    stuck = nodes - nx.ancestors(graph, "final") - {"final"}
    for n in sorted(stuck):
        diags.append(_diag(loaded, where, f"'final' is not reachable from phase '{n}'",
                           "every phase needs a path to 'final' (dead end or closed loop)"))
    return diags


def _check_faults(loaded: LoadedTaskFile, tasks: dict[str, TaskPlan]) -> list[Diagnostic]:
    diags = []
    for fi, fault in enumerate(loaded.model.faults):
        task = tasks.get(fault.task)
        if task is None or fault.phase is None:
            continue  # unknown task names are reported by the spec layer
        names = [p.name for p in task.phases]
        if fault.phase not in names:
            close = difflib.get_close_matches(fault.phase, names, n=1)
            hint = (f"did you mean '{close[0]}'? " if close else "") + \
                f"phases of task '{task.name}': {', '.join(names)}"
            diags.append(_diag(loaded, ("faults", fi, "phase"),
                               f"task '{task.name}' has no phase '{fault.phase}'", hint))
        hand = getattr(fault, "hand", None)
        if fault.kind == "grasp-slip" and hand is not None:
            hands = _primitive_hands(task.primitives[0]) if task.primitives else ()
            if hand not in hands:
                diags.append(_diag(loaded, ("faults", fi, "hand"),
                                   f"task '{task.name}' does not grasp with the {hand} hand",
                                   f"its hands: {', '.join(hands)}"))
    return diags


def _primitive_hands(primitive: dict) -> tuple[str, ...]:
    """Hands (``left``/``right``) a plan primitive grasps with."""
    return ("left", "right") if primitive.get("arms") == "dual" else (str(primitive.get("hand")),)


def _diag(loaded: LoadedTaskFile, path: tuple, message: str, hint: str | None) -> Diagnostic:
    line, col = loaded.locate(path)
    return Diagnostic(level="error", file=str(loaded.path), line=line, col=col,
                      yaml_path=_yaml_path(path), message=message, hint=hint)


def _yaml_path(path: tuple) -> str:
    out = ""
    for part in path:
        out += f"[{part}]" if isinstance(part, int) else (f".{part}" if out else str(part))
    return out


def _edge_order(edge: tuple) -> tuple:
    u, v, data = edge
    return (u, data["outcome"], v)


def _known(obj: Any) -> dict[str, Any]:
    """The robot-visible part of an object model (everything but ``sim``)."""
    known = obj.known_model()
    return known.model_dump(mode="json") if hasattr(known, "model_dump") else dict(known)


def _truth(obj: Any) -> dict[str, Any]:
    sim = getattr(obj, "sim", None)
    return sim.model_dump(mode="json", exclude_none=True) if sim is not None else {}


def _settings(model: Any) -> dict[str, Any]:
    run = getattr(model, "run", None)
    return run.model_dump(mode="json") if run is not None else {}

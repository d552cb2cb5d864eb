"""The ``csgc`` command line.

Light commands (``validate``, ``compile``, ``graph``, ``schema``, ``strategies``) import
only the spec, graph and compiler layers; MuJoCo and PlaCo are imported inside ``run``
alone, so validating task files in CI stays fast.

Exit codes: 0 success, 2 invalid input (diagnostics printed as FILE:LINE:COL), 1 internal
error (no traceback unless ``--debug``), 3 a task failed at run time. ``sweep`` exits 0
when every run was run and recorded, whatever the runs' own outcomes (they are in its
table and files).
"""

from __future__ import annotations

import json
import sys
from enum import Enum
from pathlib import Path
from typing import Callable, List, Optional, TypeVar

import typer
from rich.console import Console

app = typer.Typer(
    name="csgc",
    help="Describe humanoid object manipulation by contact states, compile it into Contact "
    "States Graphs, and execute it.",
    no_args_is_help=True,
    add_completion=False,
    pretty_exceptions_enable=False,
)
graph_app = typer.Typer(help="Export the Contact States Graphs of a task file.",
                        no_args_is_help=True)
app.add_typer(graph_app, name="graph")

EXIT_OK, EXIT_INTERNAL, EXIT_INVALID, EXIT_TASK_FAILED = 0, 1, 2, 3

_state = {"debug": False}
out = Console(highlight=False, soft_wrap=True, emoji=False)
err = Console(stderr=True, highlight=False, soft_wrap=True, emoji=False)

T = TypeVar("T")

SetOption = typer.Option(
    None, "--set", metavar="PATH=VALUE",
    help="Override a field after loading, value read as YAML; repeatable "
    "(e.g. --set objects.basket.sim.mass_kg=5.3, --set tasks.0.objective.hinge_deg=60).",
)


PluginsOption = typer.Option(
    False, "--plugins",
    help="Also load Manipulation Strategies installed under the 'csgc.strategies' entry "
    "point group (third-party code: off unless asked).")


def _load_plugins(enabled: bool) -> None:
    """With ``--plugins``: the object kinds (entry point group ``csgc.object_kinds``) and
    the strategies (``csgc.strategies``) of installed plug-in packages."""
    if enabled:
        from csgc.object_kinds import load_plugin_kinds
        from csgc.strategies import load_entry_point_strategies

        for name in load_plugin_kinds():
            err.print(f"loaded object-kind plug-in '{name}'", markup=False)
        for name in load_entry_point_strategies():
            err.print(f"loaded strategy plug-in '{name}'", markup=False)


class DiagFormat(str, Enum):
    text = "text"
    json = "json"
    github = "github"


class GraphFormat(str, Enum):
    dot = "dot"
    json = "json"
    mermaid = "mermaid"
    svg = "svg"
    png = "png"


@app.callback()
def _main(debug: bool = typer.Option(False, "--debug", help="Show tracebacks of internal errors.")
          ) -> None:
    _state["debug"] = debug


def _guarded(fn: Callable[[], T]) -> T:
    """Run a command body: SpecError -> diagnostics + exit 2; other errors -> exit 1."""
    from csgc.spec.diagnostics import SpecError, format_text

    try:
        return fn()
    except SpecError as exc:
        for d in exc.diagnostics:
            err.print(format_text(d), markup=False)
        n = sum(1 for d in exc.diagnostics if d.level == "error")
        err.print(f"{n} error{'s' if n != 1 else ''}", style="bold red")
        raise typer.Exit(EXIT_INVALID)
    except typer.Exit:
        raise
    except KeyboardInterrupt:
        err.print("interrupted")
        raise typer.Exit(130)
    except Exception as exc:  # noqa: BLE001 - the CLI's last line of defence
        if _state["debug"]:
            raise
        err.print(f"internal error: {type(exc).__name__}: {exc} (run with --debug for the "
                  "traceback, and please report it)", markup=False)
        raise typer.Exit(EXIT_INTERNAL)


def _usage_error(message: str, hint: str | None = None) -> None:
    err.print(f"error: {message}", markup=False)
    if hint:
        err.print(f"  hint: {hint}", markup=False)
    raise typer.Exit(EXIT_INVALID)


def _require_tasks(plan, requested, file: Path) -> None:
    """Exit 2 with a did-you-mean hint if a requested task is not in the plan."""
    names = [t.name for t in plan.tasks]
    for name in requested:
        if name not in names:
            import difflib

            close = difflib.get_close_matches(name, names, n=1)
            _usage_error(f"no task '{name}' in {file}",
                         (f"did you mean '{close[0]}'? " if close else "")
                         + f"tasks: {', '.join(names)}")


@app.command()
def validate(
    files: List[Path] = typer.Argument(..., help="Task files to check."),
    fmt: DiagFormat = typer.Option(DiagFormat.text, "--format", help="Diagnostics format."),
    sets: Optional[List[str]] = SetOption,
    plugins: bool = PluginsOption,
) -> None:
    """Check task files (schema, references, graphs, strategies); for CI and pre-commit."""

    def body() -> None:
        from csgc.compiler import CompileContext, compile_file_warned

        _load_plugins(plugins)
        from csgc.spec.diagnostics import SpecError, format_github, format_text, to_json

        ctx = CompileContext.default()
        all_diags, results = [], []
        for f in files:
            try:
                plan, warned = compile_file_warned(f, sets or (), ctx)
                all_diags.extend(warned)
                results.append({"file": str(f), "ok": True,
                                "tasks": len(plan.tasks),
                                "phases": sum(len(t.phases) for t in plan.tasks),
                                "diagnostics": [to_json(d) for d in warned]})
            except SpecError as exc:
                all_diags.extend(exc.diagnostics)
                results.append({"file": str(f), "ok": False,
                                "diagnostics": [to_json(d) for d in exc.diagnostics]})
        failed = any(not r["ok"] for r in results)
        if fmt is DiagFormat.json:
            out.print_json(json.dumps({"ok": not failed, "files": results}))
        else:
            render = format_github if fmt is DiagFormat.github else format_text
            for d in all_diags:
                (out if fmt is DiagFormat.github else err).print(render(d), markup=False)
            if fmt is DiagFormat.text:
                for r in results:
                    if r["ok"]:
                        n = len(r["diagnostics"])
                        warned = f", {n} warning{'s' if n != 1 else ''}" if n else ""
                        err.print(f"{r['file']}: ok ({r['tasks']} tasks, {r['phases']} phases "
                                  f"in their graphs{warned})", markup=False)
        if failed:
            raise typer.Exit(EXIT_INVALID)

    _guarded(body)


@app.command("compile")
def compile_cmd(
    file: Path = typer.Argument(..., help="Task file."),
    output: Optional[Path] = typer.Option(None, "-o", "--output", help="Write the plan JSON here."),
    as_json: bool = typer.Option(False, "--json", help="Print the plan JSON on stdout."),
    sets: Optional[List[str]] = SetOption,
    plugins: bool = PluginsOption,
) -> None:
    """Compile a task file into a Plan: one CSG per task with a strategy on every phase."""

    def body() -> None:
        from csgc.atomic_write import write_atomic
        from csgc.compiler import compile_file_warned

        _load_plugins(plugins)
        plan, warned = compile_file_warned(file, sets or ())
        _print_warnings(warned)
        text = json.dumps(plan.to_json_dict(), indent=2, sort_keys=False) + "\n"
        if output:
            write_atomic(output, text)
        if as_json:
            sys.stdout.write(text)
            return
        _print_plan_summary(plan)
        if output:
            err.print(f"plan written to {output}", markup=False)

    _guarded(body)


def _print_warnings(warned) -> None:
    """Warnings (values outside the envelope the robot may still manage) on stderr."""
    from csgc.spec.diagnostics import format_text

    for d in warned:
        err.print(format_text(d), markup=False)


def _print_plan_summary(plan) -> None:
    from rich.table import Table

    table = Table(title=f"{plan.source} — robot {plan.robot}", title_justify="left")
    for col in ("task", "object", "primitives", "phases", "arcs", "strategies"):
        table.add_column(col)
    for t in plan.tasks:
        prims = ", ".join(f"{p['arms']}-arm {p['type']}" for p in t.primitives)
        strategies = sorted({p.strategy for p in t.phases if p.strategy})
        table.add_row(t.name, t.object, prims, str(len(t.phases)), str(len(t.arcs)),
                      ", ".join(strategies))
    out.print(table)


@graph_app.command("export")
def graph_export(
    file: Path = typer.Argument(..., help="Task file."),
    task: Optional[str] = typer.Option(None, "--task", help="Only this task (default: all)."),
    fmt: GraphFormat = typer.Option(GraphFormat.dot, "--format", help="Output format."),
    output: Optional[Path] = typer.Option(
        None, "-o", "--output",
        help="Output file. With several tasks: a name with the format's extension "
             "(g.svg) gives one file per task next to it (g-<task>.svg); a folder (an "
             "existing one, or a name without extension) receives <task>.<format>."),
    sets: Optional[List[str]] = SetOption,
) -> None:
    """Export CSGs as DOT, JSON or Mermaid; SVG/PNG through Graphviz when installed."""

    def body() -> None:
        from csgc.atomic_write import write_atomic
        from csgc.compiler import compile_file
        from csgc.graph import export

        plan = compile_file(file, sets or ())
        tasks = list(plan.tasks)
        if task is not None:
            _require_tasks(plan, [task], file)
            tasks = [plan.task(task)]
        try:
            rendered = {t.name: _render_graph(export, t.graph(), fmt) for t in tasks}
        except export.GraphvizNotFoundError:
            _usage_error(f"--format {fmt.value} needs Graphviz's 'dot' program, which is "
                         "not on PATH",
                         "install Graphviz (apt-get install graphviz, brew install graphviz "
                         "or conda install graphviz), or export --format dot/json/mermaid")
        binary = fmt in (GraphFormat.svg, GraphFormat.png)
        if output is None:
            if binary:
                _usage_error(f"--format {fmt.value} writes binary data", "give -o FILE")
            if fmt is GraphFormat.json:
                doc = next(iter(rendered.values())) if len(rendered) == 1 else rendered
                sys.stdout.write(json.dumps(doc, indent=2) + "\n")
            else:
                sys.stdout.write("\n".join(rendered.values()))
            return
        if len(rendered) == 1:
            write_atomic(output, _as_payload(next(iter(rendered.values()))))
            err.print(f"wrote {output}", markup=False)
            return
        for name, data in rendered.items():
            target = _per_task_path(output, name, fmt.value)
            write_atomic(target, _as_payload(data))
            err.print(f"wrote {target}", markup=False)

    _guarded(body)


def _per_task_path(output: Path, task: str, ext: str) -> Path:
    """Where ``graph export -o OUTPUT`` writes task ``task`` of several: next to
    ``OUTPUT`` as ``<stem>-<task>.<ext>`` when OUTPUT names a file of the format
    (``g.svg``), else inside the folder OUTPUT as ``<task>.<ext>``."""
    if not output.is_dir() and output.suffix.lower() == f".{ext}":
        return output.with_name(f"{output.stem}-{task}{output.suffix}")
    return output / f"{task}.{ext}"


def _render_graph(export, g, fmt: GraphFormat):
    if fmt is GraphFormat.dot:
        return export.to_dot(g)
    if fmt is GraphFormat.json:
        return export.to_json(g)
    if fmt is GraphFormat.mermaid:
        return export.to_mermaid(g)
    return export.render(export.to_dot(g), fmt.value)


def _as_payload(data) -> str | bytes:
    if isinstance(data, (bytes, str)):
        return data
    return json.dumps(data, indent=2) + "\n"


@app.command()
def schema(
    output: Optional[Path] = typer.Option(None, "-o", "--output", help="Write the schema here."),
) -> None:
    """Print the JSON Schema of the task file (for yaml-language-server and editors)."""

    def body() -> None:
        from csgc.atomic_write import write_atomic
        from csgc.spec.schema import task_file_json_schema

        text = json.dumps(task_file_json_schema(), indent=2) + "\n"
        if output:
            write_atomic(output, text)
            err.print(f"wrote {output}", markup=False)
        else:
            sys.stdout.write(text)

    _guarded(body)


@app.command()
def strategies(
    as_json: bool = typer.Option(False, "--json", help="Machine-readable output."),
    plugins: bool = PluginsOption,
) -> None:
    """List the registered Manipulation Strategies and the phases they serve."""

    def body() -> None:
        from csgc.strategies import REGISTRY
        from csgc.strategies.registry import strategy_table

        _load_plugins(plugins)
        rows = strategy_table(REGISTRY)
        if as_json:
            sys.stdout.write(json.dumps(rows, indent=2) + "\n")
            return
        from rich.table import Table

        table = Table(title="Manipulation Strategies", title_justify="left")
        for col in ("name", "family", "serves", "outcomes", "estimators", "behaviour"):
            table.add_column(col)
        from rich.markup import escape

        for r in rows:  # escaped: rich would take "[co-manip]" in a phase key for markup
            table.add_row(escape(r["name"]), escape(r["family"]),
                          escape("\n".join(r["serves"])), escape(", ".join(r["outcomes"])),
                          escape(", ".join(r["estimators"])),
                          "implemented" if r["implemented"] else "declared only")
        out.print(table)

    _guarded(body)


NoiseOption = typer.Option(
    False, "--noise",
    help="Add the datasheet sensor noise model (F/T noise and drifting offsets, encoder "
         "quantisation, IMU noise, bias and attitude error; docs/noise.md). Default: "
         "exact sensors.")
KeepGoingOption = typer.Option(
    False, "--keep-going/--stop-on-failure",
    help="After a failed task, go on with the next one (default: stop; the world "
         "carries over, so later tasks would start from the failed one's mess).")
RerunOption = typer.Option(
    False, "--rerun",
    help="Stream the run live to a rerun viewer window (needs the viz extra and a "
         "display; csgc view DIR replays it afterwards).")
RerunSaveOption = typer.Option(
    None, "--rerun-save", metavar="OUT.rrd",
    help="Stream the run live into this rerun recording file instead of a window "
         "(no display needed; open it with: rerun OUT.rrd).")
VideoOption = typer.Option(
    None, "--video", metavar="OUT.mp4",
    help="After the run, render it to this video (as csgc render DIR -o OUT.mp4: "
         "1280x720, 30 fps).")


def _require_display() -> None:
    """``--viewer`` without a display is a usage error (exit 2) with a hint."""
    import os

    if not (os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY")):
        _usage_error("--viewer needs a display, and none was found (DISPLAY and "
                     "WAYLAND_DISPLAY are unset)",
                     "run without --viewer (the run directory has everything), or "
                     "under a virtual display: xvfb-run csgc run ... --viewer")


def _after_run(summary: dict, target: Path, plots: bool, video: Optional[Path],
               as_json: bool, n_tasks: int) -> int:
    """The plots and the video of a finished run, and its exit code: 130 interrupted,
    0 when all ``n_tasks`` tasks ran and succeeded, else 3."""
    if plots:
        from csgc.runtime.plots import plot_run

        for path in plot_run(target):
            err.print(f"plot: {path}", markup=False)
    if summary["interrupted"]:
        return 130
    if video is not None:
        _render_video(target, video, show_progress=not as_json)
    ok = summary["tasks"] and all(t["success"] for t in summary["tasks"]) \
        and len(summary["tasks"]) == n_tasks
    return EXIT_OK if ok else EXIT_TASK_FAILED


@app.command()
def run(
    file: Path = typer.Argument(..., help="Task file."),
    out_dir: Optional[Path] = typer.Option(
        None, "--out", help="Run directory (default: a new runs/<file>-<time>[-N])."),
    overwrite: bool = typer.Option(
        False, "--overwrite",
        help="Replace the run already in --out DIR (default: refuse such a folder)."),
    seed: Optional[int] = typer.Option(None, "--seed", help="Seed (default: the file's run.seed)."),
    sets: Optional[List[str]] = SetOption,
    task: Optional[List[str]] = typer.Option(None, "--task", help="Run only this task; repeatable."),
    viewer: bool = typer.Option(False, "--viewer", help="Open MuJoCo's interactive viewer."),
    as_json: bool = typer.Option(False, "--json",
                                 help="Machine output: progress and summary as JSON lines."),
    noise: bool = NoiseOption,
    plots: bool = typer.Option(True, "--plots/--no-plots",
                               help="Write phase, force and estimate plots into DIR/plots."),
    keep_going: bool = KeepGoingOption,
    rerun: bool = RerunOption,
    rerun_save: Optional[Path] = RerunSaveOption,
    video: Optional[Path] = VideoOption,
    plugins: bool = PluginsOption,
) -> None:
    """Execute the task file on the simulated humanoid (MuJoCo + PlaCo)."""

    def body() -> int:
        from csgc.compiler import CompileContext, compile_loaded, load_checked

        _load_plugins(plugins)
        ctx = CompileContext.default()
        loaded = load_checked(file, sets or (), ctx)
        plan = compile_loaded(loaded, ctx)
        _print_warnings(loaded.envelope_warnings)
        names = [t.name for t in plan.tasks]
        _require_tasks(plan, task or (), file)
        if viewer:
            _require_display()
        if video is not None:  # before the run: a missing tool must not cost a run
            _check_video_tools(video)
        live = _open_live_view(file, rerun, rerun_save)
        from csgc.runtime.progress_display import make_progress
        from csgc.runtime.runner import Runner, RunOptions

        run_seed = seed if seed is not None else int(plan.settings.get("seed", 0))
        from csgc.runtime.run_log import RunDirError, claim_default_run_dir, prepare_run_dir

        try:  # before the world is built: refuse a folder with a run, prove it writable
            target = (prepare_run_dir(out_dir, overwrite=overwrite) if out_dir is not None
                      else claim_default_run_dir(file.stem))
        except RunDirError as exc:
            _usage_error(exc.message, exc.hint)
        display = make_progress(as_json=as_json, console=err)
        options = RunOptions(out_dir=target, seed=run_seed, tasks=task or None,
                             sensor_noise=noise, keep_going=keep_going)
        if noise:
            from csgc.sim.noise import NoiseConfig

            err.print(f"sensor noise (docs/noise.md): {NoiseConfig.datasheet().describe()}",
                      markup=False)
        from csgc.sim.rest_check import WorldNotAtRest, message
        from csgc.spec.diagnostics import SpecError

        with display:
            runner = Runner(plan, loaded.model, options, on_progress=display.update,
                            viewer=viewer)
            if live is not None:
                runner.add_listener(live)
            try:
                summary = runner.run()
            except WorldNotAtRest as exc:  # an object placed unstably: the file's fault
                raise SpecError([loaded.diagnostic(("objects", m.name, "pose"),
                                                   message(m, exc.settle_s), m.hint())
                                 for m in exc.motions]) from None
        display.finish(summary, target, {t.name: len(t.phases) for t in plan.tasks})
        return _after_run(summary, target, plots, video, as_json, len(task or names))

    code = _guarded(body)
    raise typer.Exit(code)


@app.command()
def sweep(
    file: Path = typer.Argument(..., help="Task file."),
    seeds: str = typer.Option(..., "--seeds", metavar="A..B",
                              help="Seeds to run: A..B (inclusive), one seed, or a list 1,4,7."),
    out_dir: Path = typer.Option(..., "--out", help="Sweep folder (resumed if it holds this "
                                 "sweep: finished runs are skipped)."),
    sets: Optional[List[str]] = SetOption,
    varies: Optional[List[str]] = typer.Option(
        None, "--vary", metavar="PATH=LO..HI",
        help="Draw PATH per seed, uniform in [LO, HI] (reproducible from the seed and the "
             "path); repeatable (e.g. --vary objects.cart.sim.resistance_force_n=4.5..10.5)."),
    jobs: Optional[int] = typer.Option(
        None, "--jobs", min=1,
        help="Runs at a time in the local process pool (default 1); with --ray and no "
             "--ray-address: the CPUs of the local Ray instance."),
    use_ray: bool = typer.Option(False, "--ray", help="Run the runs as Ray tasks (needs Ray: "
                                 "the 'ray' extra of csgc)."),
    ray_address: Optional[str] = typer.Option(
        None, "--ray-address", metavar="ADDRESS",
        help="With --ray: the cluster to join (auto, ray://host:10001; default RAY_ADDRESS, "
             "else a new local instance)."),
    time_limit_s: float = typer.Option(1800.0, "--time-limit-s", min=0.001,
                                       help="Wall-time limit of one run (s); a run past it "
                                            "is killed and recorded as a timeout."),
    noise: bool = typer.Option(False, "--noise",
                               help="Every run with the datasheet sensor noise (csgc run "
                                    "--noise, docs/noise.md; seeded by the run's seed)."),
) -> None:
    """Run a task file once per seed (hidden sim: values drawn per seed), each run in its
    own process; writes OUT/sweep.csv, OUT/sweep.json and prints the table."""

    def body() -> int:
        from csgc.sweep.draws import SweepInputError, parse_seeds, parse_vary

        try:
            if ray_address and not use_ray:
                raise SweepInputError("--ray-address needs --ray",
                                      "add --ray, or leave --ray-address out")
            if use_ray and ray_address and jobs is not None:
                raise SweepInputError("--jobs sizes the local pool or a new local Ray "
                                      "instance; with --ray-address the cluster's CPUs decide",
                                      "leave --jobs out")
            from csgc.sweep.sweep import SweepConfig, claim_out, run_sweep, validate

            config = SweepConfig(file=file, seeds=tuple(parse_seeds(seeds)), out=out_dir,
                                 sets=tuple(sets or ()),
                                 varies=tuple(parse_vary(v) for v in varies or ()),
                                 time_limit_s=time_limit_s, noise=noise)
            validate(config)  # SpecError: the task file's diagnostics, exit 2
            if use_ray:
                from csgc.sweep.backends import ray_tasks

                backend = ray_tasks(ray_address, jobs)
            else:
                from csgc.sweep.backends import local_pool

                backend = local_pool(jobs or 1)
            claim_out(config)
        except SweepInputError as exc:
            _usage_error(exc.message, exc.hint)
        from csgc.sweep.aggregate import aggregate, table_text

        def show(rec, skipped: bool) -> None:
            sim = f"{rec.sim_time_s:.1f} s sim" if rec.sim_time_s is not None else "no sim"
            rtf = f", RTF {rec.rtf:.2f}" if rec.rtf else ""
            note = f" ({rec.detail})" if rec.detail else ""
            err.print(f"{rec.run_id}: {'done before: ' if skipped else ''}{rec.status}, "
                      f"{sim}, {rec.wall_s:.1f} s wall{rtf}{note}", markup=False)

        try:
            result = run_sweep(config, backend, on_record=show)
        except SweepInputError as exc:  # e.g. the Ray cluster cannot be joined
            _usage_error(exc.message, exc.hint)
        sys.stdout.write(table_text(aggregate(result.records)))
        err.print(f"{len(result.ran)} run(s) now, {len(result.skipped)} done before; "
                  f"wrote {out_dir / 'sweep.csv'} and {out_dir / 'sweep.json'}", markup=False)
        return EXIT_OK

    raise typer.Exit(_guarded(body))


def _open_live_view(file: Path, window: bool, save: Optional[Path]):
    """The live rerun view of ``run --rerun`` / ``--rerun-save`` (None without either);
    exit 2 before the run without rerun, a display for a window, or an ``.rrd`` name."""
    if not window and save is None:
        return None
    from csgc.viz import ViewError
    from csgc.viz.stream import open_recording

    try:
        from csgc.viz.live import LiveRerun

        return LiveRerun(open_recording(f"{file.name} (live)", save))
    except ViewError as exc:
        _usage_error(str(exc), exc.hint)


def _check_video_tools(video: Path) -> None:
    """Exit 2 unless ffmpeg and an off-screen GL context are there (``run --video``)."""
    from csgc.video import RenderError
    from csgc.video.render import check_video_tools

    if video.suffix.lower() not in (".mp4", ".mkv", ".mov"):
        _usage_error(f"--video {video}: the video file must end in .mp4 (or .mkv, .mov)")
    try:
        check_video_tools()
    except RenderError as exc:
        _usage_error(str(exc), exc.hint)


def _render_video(run_dir: Path, output: Optional[Path], fps: float = 30.0,
                  size: str = "1280x720", show_progress: bool = True,
                  render_scale: float = 0.75) -> None:
    """Render a run directory (``csgc render`` and ``run --video``); RenderError -> exit 2."""
    from csgc.video import RenderError
    from csgc.video.render import parse_size, render_run

    try:
        dims = parse_size(size)
        if show_progress:
            from rich.progress import BarColumn, MofNCompleteColumn, Progress, TimeElapsedColumn

            with Progress("render", BarColumn(), MofNCompleteColumn(), TimeElapsedColumn(),
                          console=err, transient=True) as bar:
                job = bar.add_task("render", total=None)
                result = render_run(run_dir, output, fps=fps, size=dims,
                                    render_scale=render_scale,
                                    on_frame=lambda k, n: bar.update(job, completed=k, total=n))
        else:
            result = render_run(run_dir, output, fps=fps, size=dims, render_scale=render_scale)
    except RenderError as exc:
        _usage_error(str(exc), exc.hint)
    for note in result.notes:
        err.print(f"note: {note}", markup=False)
    err.print(f"video: {result.path} ({result.frames} frames, {result.size[0]}x{result.size[1]} "
              f"at {result.fps:g} fps, {result.sim_s:.1f} s of sim time, "
              f"{result.bytes / 1e6:.1f} MB, rendered in {result.wall_s:.1f} s)", markup=False)


@app.command()
def render(
    run_dir: Path = typer.Argument(..., help="A run directory written by csgc run."),
    output: Optional[Path] = typer.Option(
        None, "-o", "--output", help="Video file (default: RUN_DIR/run.mp4)."),
    fps: float = typer.Option(30.0, "--fps", help="Frames per second of sim time."),
    size: str = typer.Option("1280x720", "--size", metavar="WxH", help="Frame size in px."),
    render_scale: float = typer.Option(
        0.75, "--render-scale", min=0.25, max=1.0,
        help="Draw at this share of --size and let ffmpeg scale up (1.0: full size, about "
             "1.5x slower with a software renderer)."),
) -> None:
    """Render a recorded run off-screen as an mp4: a camera following the robot, the task,
    phase and strategy, the task's graph with the current phase, the estimates."""

    def body() -> None:
        _render_video(run_dir, output, fps, size, render_scale=render_scale)

    _guarded(body)


@app.command()
def view(
    run_dir: Path = typer.Argument(..., help="A run directory written by csgc run."),
    save: Optional[Path] = typer.Option(
        None, "--save", metavar="OUT.rrd",
        help="Write the rerun recording to this file instead of opening a viewer window "
             "(no display needed; open it later with: rerun OUT.rrd)."),
) -> None:
    """Open a recorded run in the rerun viewer: the 3D scene, the current task's graph with
    its phase, wrenches, ZMP and support margin, estimates against truth, the events, on
    one time slider (needs rerun-sdk, the viz extra; docs/viewing.md)."""

    def body() -> None:
        from csgc.viz import ViewError
        from csgc.viz.recorded import view_run

        try:
            result = view_run(run_dir, save)
        except ViewError as exc:
            _usage_error(str(exc), exc.hint)
        for note in result.notes:
            err.print(f"note: {note}", markup=False)
        where = f"wrote {save}" if save is not None else "sent to the rerun viewer"
        err.print(f"{where}: {result.rows} replay rows, {result.bodies} bodies, "
                  f"{result.events} events, {len(result.estimates)} estimates with truth",
                  markup=False)

    _guarded(body)


@app.command()
def plot(run_dir: Path = typer.Argument(..., help="A run directory written by csgc run.")) -> None:
    """Draw the plots of a run directory (phases, forces, estimates vs truth) as PNG."""

    def body() -> None:
        if not (run_dir / "summary.json").is_file():
            _usage_error(f"{run_dir} is not a run directory (no summary.json)",
                         "give the --out folder of a csgc run")
        from csgc.runtime.plots import plot_run

        for path in plot_run(run_dir):
            err.print(f"wrote {path}", markup=False)

    _guarded(body)


@app.command()
def report(
    run_dir: Path = typer.Argument(..., help="A run directory written by csgc run."),
    out_dir: Optional[Path] = typer.Option(
        None, "-o", "--out", help="Output directory (default: RUN_DIR/report)."),
) -> None:
    """Report of a run: Table I (estimates, truth, error, paper), Fig. 9-style plots, the
    graphs with the phases visited, as report.md, report.json and report.html."""

    def body() -> None:
        from csgc.report import RunDirError, build_report

        try:
            paths = build_report(run_dir, out_dir)
        except RunDirError as exc:
            _usage_error(str(exc), "give the --out folder of a csgc run")
        for path in paths:
            err.print(f"wrote {path}", markup=False)

    _guarded(body)


def main() -> None:  # pragma: no cover - console entry point
    app()


if __name__ == "__main__":  # pragma: no cover
    main()

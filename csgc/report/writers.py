"""Writing the report: ``report.md``, ``report.json`` and one self-contained ``report.html``.

All three come from one :class:`Report` (built by :func:`csgc.report.build_report`).
The Markdown links the PNG files beside it; the HTML inlines them as base64 data URIs,
so the page can be mailed or archived alone. ``report.json`` holds the same content as
data (rows with estimate, truth, errors, paper values; figure files or why they are
missing; the arcs taken per task).
"""

from __future__ import annotations

import base64
import html
import json
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from csgc.atomic_write import write_atomic
from csgc.report.figures import Figure
from csgc.report.graphs import GraphDrawing
from csgc.report.table import Row

JSON_FORMAT = "csgc-report"
JSON_VERSION = 1


@dataclass
class Report:
    """Everything the report shows (figure paths are inside the output directory)."""

    run_dir: Path
    summary: dict[str, Any]
    table: list[Row]
    others: list[Row]
    untested: dict[str, list[str]]
    grasps: list[dict[str, Any]]
    figures: list[Figure]
    graphs: list[GraphDrawing]
    notes: list[str] = field(default_factory=list)
    tasks: list[dict[str, Any]] = field(default_factory=list)
    """Per task: the robot's verdict and the objective in truth (csgc.report.outcomes)."""
    recoveries: list[dict[str, Any]] = field(default_factory=list)
    """Recovery events in run order (csgc.report.outcomes.recovery_rows)."""


def _task_lines(rep: "Report") -> list[str]:
    lines = ["| task | object | robot | objective in truth | s |", "|---|---|---|---|---:|"]
    for r in rep.tasks:
        verdict = "success" if r["success"] else f"**failed**: {r['reason']}"
        dur = "–" if r["duration_s"] is None else f"{r['duration_s']:.0f}"
        lines.append(f"| {r['task']} | {r['object']} | {verdict} | {r['objective']} | {dur} |")
    if rep.recoveries:
        lines += ["", "Recoveries and unexpected contacts:", ""]
        lines += [f"- {r['t']:.1f} s, {r['task']}: {r['text']}" for r in rep.recoveries]
    return lines


def fmt_value(value: Any, unit: str = "") -> str:
    """A number (or vector) with 4 significant digits and its unit; '–' for none."""
    if value is None:
        return "–"
    if isinstance(value, (list, tuple)):
        inner = " ".join(f"{float(v):.4g}" for v in value)
        return f"[{inner}] {unit}".strip()
    if isinstance(value, (int, float)):
        return f"{float(value):.4g} {unit}".strip()
    return str(value)


def fmt_error(row: Row) -> str:
    """Scalar: signed % of the truth; vector: Δ = norm of the difference (mm for metres)
    and that in % of the truth's norm."""
    if row.status != "ok" or row.error_abs is None:
        return row.status if row.status != "ok" else "–"
    if isinstance(row.estimate, (list, tuple)):
        pct = f" ({row.error_pct:.2f} %)" if row.error_pct is not None else ""
        if row.unit == "m":
            return f"Δ {1000 * row.error_abs:.1f} mm{pct}"
        return f"Δ {row.error_abs:.3g} {row.unit}{pct}"
    if row.error_pct is None:
        return f"{row.error_abs:.3g} {row.unit}"
    return f"{row.error_pct:+.3f} %" if abs(row.error_pct) < 0.1 else f"{row.error_pct:+.2f} %"


def _paper(row: Row) -> str:
    if row.paper is None:
        return "–"
    text = fmt_value(row.paper, row.unit)
    if row.paper_truth is not None:
        text += f" (truth {fmt_value(row.paper_truth, row.unit)}"
        if row.paper_error_pct is not None:
            text += f", {row.paper_error_pct:+.2f} %"
        text += ")"
    return text


def _md_table(rows: list[Row], with_paper: bool) -> list[str]:
    head = "| estimate | task | run's estimate | truth (sim) | error |"
    rule = "|---|---|---:|---:|---:|"
    if with_paper:
        head += " paper |"
        rule += "---:|"
    lines = [head, rule]
    for r in rows:
        line = (f"| {r.label} | {r.task} | {fmt_value(r.estimate, r.unit)} | "
                f"{fmt_value(r.truth, r.unit)} | {fmt_error(r)} |")
        if with_paper:
            line += f" {_paper(r)} |"
        lines.append(line)
    return lines


def _run_line(summary: dict[str, Any]) -> str:
    tasks = summary.get("tasks") or []
    ok = sum(1 for t in tasks if t.get("success"))
    parts = [f"file `{summary.get('file')}`", f"robot {summary.get('robot')}",
             f"seed {summary.get('seed')}",
             f"sim {float(summary.get('sim_time_s') or 0):.1f} s",
             f"{ok}/{len(tasks)} tasks succeeded"]
    if summary.get("skipped_tasks"):
        parts.append("skipped: " + ", ".join(summary["skipped_tasks"]))
    if summary.get("fell"):
        parts.append("**the robot fell**")
    if summary.get("interrupted") or summary.get("status") == "running":
        parts.append(f"status {summary.get('status')}")
    return "; ".join(parts)


def _grasp_lines(grasps: list[dict[str, Any]]) -> list[str]:
    lines = ["| t (s) | task | hand | classified | distances (rad) | sim: holding | agrees |",
             "|---:|---|---|---|---|---|---|"]
    for g in grasps:
        d = ", ".join(f"{k} {float(v):.3f}" for k, v in g["distances_rad"].items())
        held = {True: "yes", False: "no", None: "–"}[g["sim_holding"]]
        agrees = {True: "yes", False: "**no**", None: "–"}[g["agrees"]]
        lines.append(f"| {g['t']:.2f} | {g['task']} | {g['hand']} | {g['label']} | {d} | "
                     f"{held} | {agrees} |")
    return lines


def to_markdown(rep: Report, out_dir: Path) -> str:
    """The report as Markdown; images linked relative to ``out_dir``."""
    def rel(p: Path) -> str:
        try:
            return str(p.relative_to(out_dir))
        except ValueError:
            return str(p)

    lines = [f"# csgc run report: {rep.run_dir}", "", _run_line(rep.summary), ""]
    if rep.tasks:
        lines += ["## Tasks", ""] + _task_lines(rep) + [""]
    lines += ["## Table I: estimates against the simulator's truth and the paper", ""]
    if rep.table:
        lines += _md_table(rep.table, with_paper=True)
        lines += ["", "Truth: the simulator's value when the estimate was published. Error: "
                  "(estimate − truth)/truth for scalars; for the COM the distance."]
    else:
        lines.append("No task of this run matches a row of the paper's Table I "
                     "(cart, basket).")
    lines += ["", "## Other estimates with a truth", ""]
    lines += _md_table(rep.others, with_paper=False) if rep.others else \
        ["None in this run."]
    if rep.untested:
        lines += ["", "Estimates without a truth in the simulator: " + "; ".join(
            f"{task}: {', '.join(keys)}" for task, keys in rep.untested.items())]
    if rep.grasps:
        lines += ["", "## Grasp classifications", ""] + _grasp_lines(rep.grasps)
    lines += ["", "## Figures", ""]
    for fig in rep.figures:
        lines.append(f"### {fig.title}")
        lines.append("")
        if fig.path is None:
            lines.append(f"Not drawn: {fig.missing}.")
        else:
            lines += [f"![{fig.title}]({rel(fig.path)})", "", fig.caption]
        lines.append("")
    lines += ["## Contact States Graphs with the run's path", "",
              "Visited phases in red; arcs taken in red, numbered in run order.", ""]
    for g in rep.graphs:
        lines += [f"### {g.task}", ""]
        if g.path is not None:
            lines += [f"![graph of {g.task}]({rel(g.path)})", ""]
        elif g.missing:
            lines += [f"Graph not drawn: {g.missing}.", ""]
        if g.steps:
            lines += ["<details><summary>arcs taken</summary>", "", "```"]
            lines += [s.text() for s in g.steps] + ["```", "", "</details>", ""]
    if rep.notes:
        lines += ["## Notes", ""] + [f"- {n}" for n in rep.notes] + [""]
    return "\n".join(lines).rstrip() + "\n"


def to_json(rep: Report, out_dir: Path) -> dict[str, Any]:
    """The report as data (paths relative to ``out_dir``)."""
    def rel(p: Path | None) -> str | None:
        if p is None:
            return None
        try:
            return str(p.relative_to(out_dir))
        except ValueError:
            return str(p)

    return {
        "format": JSON_FORMAT, "version": JSON_VERSION, "run_dir": str(rep.run_dir),
        "run": {k: rep.summary.get(k) for k in ("file", "robot", "seed", "status", "sim_time_s",
                                                 "fell", "interrupted", "skipped_tasks")},
        "tasks": rep.tasks,
        "recoveries": rep.recoveries,
        "table_1": [r.as_dict() for r in rep.table],
        "other_estimates": [r.as_dict() for r in rep.others],
        "estimates_without_truth": rep.untested,
        "grasps": rep.grasps,
        "figures": [{"key": f.key, "title": f.title, "path": rel(f.path), "missing": f.missing}
                    for f in rep.figures],
        "graphs": [{"task": g.task, "path": rel(g.path), "missing": g.missing,
                    "steps": [{"n": s.number, "source": s.source, "outcome": s.outcome,
                               "target": s.target, "t": s.t} for s in g.steps]}
                   for g in rep.graphs],
        "notes": rep.notes,
    }


_CSS = """
body{font-family:Helvetica,Arial,sans-serif;max-width:1150px;margin:1.5em auto;padding:0 1em;
color:#222} table{border-collapse:collapse;margin:.5em 0;font-size:14px}
th,td{border:1px solid #ccc;padding:3px 8px} th{background:#f0f0f0} td.n{text-align:right}
img{max-width:100%;border:1px solid #eee;margin:.3em 0} .missing{color:#888;font-style:italic}
.bad{color:#b00;font-weight:bold} pre{background:#f7f7f7;padding:.5em;font-size:12px}
h2{border-bottom:1px solid #ddd;padding-bottom:.2em}
"""


def _img(path: Path, alt: str) -> str:
    data = base64.b64encode(path.read_bytes()).decode("ascii")
    return f'<img alt="{html.escape(alt)}" src="data:image/png;base64,{data}">'


def _html_table(rows: list[Row], with_paper: bool) -> str:
    e = html.escape
    head = ["estimate", "task", "run's estimate", "truth (sim)", "error"] + \
        (["paper"] if with_paper else [])
    out = ["<table><tr>" + "".join(f"<th>{h}</th>" for h in head) + "</tr>"]
    for r in rows:
        cells = [e(r.label), e(str(r.task)), fmt_value(r.estimate, r.unit),
                 fmt_value(r.truth, r.unit), fmt_error(r)] + ([_paper(r)] if with_paper else [])
        out.append("<tr>" + "".join(
            f'<td{" class=n" if i >= 2 else ""}>{e(c) if i >= 2 else c}</td>'
            for i, c in enumerate(cells)) + "</tr>")
    out.append("</table>")
    return "\n".join(out)


def to_html(rep: Report) -> str:
    """One self-contained HTML page (PNG images inlined as data URIs)."""
    e = html.escape
    parts = ["<!DOCTYPE html><html><head><meta charset='utf-8'>",
             f"<title>csgc report: {e(str(rep.run_dir))}</title><style>{_CSS}</style></head><body>",
             f"<h1>csgc run report</h1><p><code>{e(str(rep.run_dir))}</code></p>",
             f"<p>{e(_run_line(rep.summary)).replace('**', '')}</p>"]
    if rep.tasks:
        parts.append("<h2>Tasks</h2><table><tr><th>task</th><th>object</th><th>robot</th>"
                     "<th>objective in truth</th><th>s</th></tr>")
        for r in rep.tasks:
            verdict = "success" if r["success"] else f"<span class=bad>failed</span>: {e(str(r['reason']))}"
            dur = "–" if r["duration_s"] is None else f"{r['duration_s']:.0f}"
            parts.append(f"<tr><td>{e(str(r['task']))}</td><td>{e(str(r['object']))}</td>"
                         f"<td>{verdict}</td><td>{e(r['objective'])}</td><td class=n>{dur}</td></tr>")
        parts.append("</table>")
        if rep.recoveries:
            parts.append("<p>Recoveries and unexpected contacts:</p><ul>" + "".join(
                f"<li>{r['t']:.1f} s, {e(str(r['task']))}: {e(r['text'])}</li>"
                for r in rep.recoveries) + "</ul>")
    parts.append("<h2>Table I: estimates against the simulator's truth and the paper</h2>")
    if rep.table:
        parts.append(_html_table(rep.table, with_paper=True))
        parts.append("<p>Truth: the simulator's value when the estimate was published. "
                     "Error: (estimate − truth)/truth for scalars; for the COM the distance.</p>")
    else:
        parts.append("<p class=missing>No task of this run matches a row of the paper's "
                     "Table I (cart, basket).</p>")
    parts.append("<h2>Other estimates with a truth</h2>")
    parts.append(_html_table(rep.others, False) if rep.others else
                 "<p class=missing>None in this run.</p>")
    if rep.untested:
        parts.append("<p>Estimates without a truth in the simulator: " + e("; ".join(
            f"{t}: {', '.join(k)}" for t, k in rep.untested.items())) + "</p>")
    if rep.grasps:
        parts.append("<h2>Grasp classifications</h2><table><tr><th>t (s)</th><th>task</th>"
                     "<th>hand</th><th>classified</th><th>distances (rad)</th>"
                     "<th>sim: holding</th><th>agrees</th></tr>")
        for g in rep.grasps:
            d = ", ".join(f"{k} {float(v):.3f}" for k, v in g["distances_rad"].items())
            held = {True: "yes", False: "no", None: "–"}[g["sim_holding"]]
            agrees = {True: "yes", False: "<span class=bad>no</span>", None: "–"}[g["agrees"]]
            parts.append(f"<tr><td class=n>{g['t']:.2f}</td><td>{e(str(g['task']))}</td>"
                         f"<td>{e(g['hand'])}</td><td>{e(str(g['label']))}</td><td>{e(d)}</td>"
                         f"<td>{held}</td><td>{agrees}</td></tr>")
        parts.append("</table>")
    parts.append("<h2>Figures</h2>")
    for fig in rep.figures:
        parts.append(f"<h3>{e(fig.title)}</h3>")
        if fig.path is None:
            parts.append(f"<p class=missing>Not drawn: {e(str(fig.missing))}.</p>")
        else:
            parts.append(_img(fig.path, fig.title) + f"<p>{e(fig.caption)}</p>")
    parts.append("<h2>Contact States Graphs with the run's path</h2>"
                 "<p>Visited phases in red; arcs taken in red, numbered in run order.</p>")
    for g in rep.graphs:
        parts.append(f"<h3>{e(g.task)}</h3>")
        if g.path is not None:
            parts.append(_img(g.path, f"graph of {g.task}"))
        elif g.missing:
            parts.append(f"<p class=missing>Graph not drawn: {e(g.missing)}.</p>")
        if g.steps:
            parts.append("<details><summary>arcs taken</summary><pre>" +
                         e("\n".join(s.text() for s in g.steps)) + "</pre></details>")
    if rep.notes:
        parts.append("<h2>Notes</h2><ul>" + "".join(f"<li>{e(n)}</li>" for n in rep.notes)
                     + "</ul>")
    parts.append("</body></html>")
    return "\n".join(parts) + "\n"


def write_report(rep: Report, out_dir: Path) -> list[Path]:
    """Write report.md, report.json and report.html into ``out_dir``; returns them."""
    out_dir.mkdir(parents=True, exist_ok=True)
    md, js, page = out_dir / "report.md", out_dir / "report.json", out_dir / "report.html"
    write_atomic(md, to_markdown(rep, out_dir).encode("utf-8"))
    write_atomic(js, (json.dumps(to_json(rep, out_dir), indent=2, default=str) + "\n")
                 .encode("utf-8"))
    write_atomic(page, to_html(rep).encode("utf-8"))
    return [md, js, page]

"""Diagnostics as data: what went wrong, where (file:line:col and YAML path), and a hint.

The spec layer never prints. It produces :class:`Diagnostic` records; the CLI renders
them with :func:`format_text`, :func:`format_github` or :func:`to_json` and picks the
exit code. Lines and columns are 1-based, as editors and compilers count them.
"""

from __future__ import annotations

import difflib
from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from typing import Literal

Level = Literal["error", "warning"]

PathElement = str | int
YamlPath = tuple[PathElement, ...]


@dataclass(frozen=True)
class Diagnostic:
    """One finding about a task file.

    Attributes:
        level: ``"error"`` (the file is invalid) or ``"warning"`` (valid but suspicious).
        file: the file the finding is located in, as the caller named it; findings that
            come from a ``--set`` override name the override instead (``<--set a.b=1>``).
        line: 1-based line of the offending YAML node.
        col: 1-based column of the offending YAML node.
        yaml_path: dotted/indexed path of the node, e.g. ``tasks[1].primitives[0].type``;
            empty for findings about the file as a whole.
        message: what is wrong, one sentence, no trailing period.
        hint: how to fix it (closest valid name, allowed values), or None.
    """

    level: Level
    file: str
    line: int
    col: int
    yaml_path: str
    message: str
    hint: str | None = None

    @property
    def is_error(self) -> bool:
        return self.level == "error"


class SpecError(Exception):
    """A task file (or a ``--set`` override) is invalid; carries every diagnostic found."""

    def __init__(self, diagnostics: Sequence[Diagnostic]):
        self.diagnostics: list[Diagnostic] = sort_diagnostics(diagnostics)
        errors = [d for d in self.diagnostics if d.is_error]
        first = errors[0] if errors else (self.diagnostics[0] if self.diagnostics else None)
        summary = f"{len(errors)} error(s)"
        if first is not None:
            summary += f"; first: {first.file}:{first.line}:{first.col}: {first.message}"
        super().__init__(summary)


def sort_diagnostics(diagnostics: Iterable[Diagnostic]) -> list[Diagnostic]:
    """Diagnostics in reading order (file, line, column), duplicates removed."""
    unique = list(dict.fromkeys(diagnostics))
    return sorted(unique, key=lambda d: (d.file, d.line, d.col, d.yaml_path, d.message))


def format_yaml_path(path: Sequence[PathElement]) -> str:
    """``("tasks", 1, "primitives", 0, "type")`` -> ``"tasks[1].primitives[0].type"``."""
    text = ""
    for element in path:
        if isinstance(element, int):
            text += f"[{element}]"
        else:
            text += ("." if text else "") + str(element)
    return text


def format_text(d: Diagnostic) -> str:
    """Compiler-style rendering: ``FILE:LINE:COL: error: MESSAGE`` then ``at:``/``hint:``."""
    lines = [f"{d.file}:{d.line}:{d.col}: {d.level}: {d.message}"]
    if d.yaml_path:
        lines.append(f"  at: {d.yaml_path}")
    if d.hint:
        lines.append(f"  hint: {d.hint}")
    return "\n".join(lines)


def _escape_github_data(text: str) -> str:
    return text.replace("%", "%25").replace("\r", "%0D").replace("\n", "%0A")


def _escape_github_property(text: str) -> str:
    return _escape_github_data(text).replace(":", "%3A").replace(",", "%2C")


def format_github(d: Diagnostic) -> str:
    """GitHub Actions workflow command (``::error file=F,line=L,col=C::message``)."""
    command = "error" if d.is_error else "warning"
    message = d.message
    if d.yaml_path:
        message += f" (at {d.yaml_path})"
    if d.hint:
        message += f"; hint: {d.hint}"
    props = ",".join(
        [
            f"file={_escape_github_property(d.file)}",
            f"line={d.line}",
            f"col={d.col}",
            f"title={_escape_github_property('csgc ' + d.level)}",
        ]
    )
    return f"::{command} {props}::{_escape_github_data(message)}"


def to_json(d: Diagnostic) -> dict:
    """Plain JSON-serialisable dict with the same fields as :class:`Diagnostic`."""
    return {
        "level": d.level,
        "file": d.file,
        "line": d.line,
        "col": d.col,
        "yaml_path": d.yaml_path,
        "message": d.message,
        "hint": d.hint,
    }


def did_you_mean(word: object, choices: Iterable[str], *, max_listed: int = 20) -> str | None:
    """A hint naming the closest valid choice and listing the known ones.

    ``did_you_mean("push-pul", ["push-pull", "pivot"])`` ->
    ``"did you mean 'push-pull'? known: pivot, push-pull"``. Without a close match the
    hint only lists the known choices; without choices there is no hint (None).
    """
    known = sorted({str(c) for c in choices})
    if not known:
        return None
    listed = ", ".join(known[:max_listed]) + (", ..." if len(known) > max_listed else "")
    close = difflib.get_close_matches(str(word), known, n=1, cutoff=0.6) if isinstance(
        word, str
    ) else []
    if close:
        return f"did you mean '{close[0]}'? known: {listed}"
    return f"known: {listed}"

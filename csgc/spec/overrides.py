"""``--set a.b.c=value`` overrides, applied to the raw data before validation.

Syntax: ``PATH=VALUE``. PATH is dot-separated keys, with list items by index
(``tasks.0.objective.hinge_deg`` or ``tasks[0].objective.hinge_deg``). VALUE is read as
YAML with the same safe loader as files (``5.3``, ``[0.0, 0.0, 0.1]``, ``right``,
``{xyz: [1, 0, 0]}``). Keys the models know may be created (``objects.cart.sim.mass_kg``
when the file has no ``sim:``); unknown keys and out-of-range indices are errors listing
what is valid there. The override's value is then validated like the file's own content,
and diagnostics about it name the override (``<--set objects.cart.sim.mass_kg=abc>``)
with the column inside it.
"""

from __future__ import annotations

import re
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

from csgc.spec.diagnostics import Diagnostic, SpecError, YamlPath, did_you_mean, format_yaml_path
from csgc.spec.model_paths import shape_at
from csgc.spec.yaml_source import Location, SourceMap, parse_yaml_text

_SEGMENT = re.compile(r"\[(\d+)\]|([^.\[\]]+)")


@dataclass(frozen=True)
class Override:
    """A parsed ``--set`` expression.

    ``segments`` pairs each path element with its 1-based column in ``expr``;
    ``value_col`` is the 1-based column where VALUE starts.
    """

    expr: str
    segments: tuple[tuple[str | int, int], ...]
    value_text: str
    value_col: int

    @property
    def path(self) -> YamlPath:
        return tuple(element for element, _ in self.segments)

    @property
    def label(self) -> str:
        """How diagnostics name this override as their 'file'."""
        return f"<--set {self.expr}>"


def _diag(label: str, col: int, message: str, hint: str | None = None,
          path: YamlPath = ()) -> Diagnostic:
    return Diagnostic("error", label, 1, max(1, col), format_yaml_path(path), message, hint)


def parse_override(expr: str) -> Override:
    """Split ``PATH=VALUE`` into path segments and value text (SpecError if malformed)."""
    label = f"<--set {expr}>"
    if "=" not in expr:
        raise SpecError([_diag(label, 1, "an override needs the form PATH=VALUE",
                               "e.g. --set objects.basket.sim.mass_kg=5.3")])
    path_text, value_text = expr.split("=", 1)
    if not path_text.strip():
        raise SpecError([_diag(label, 1, "the override has an empty path",
                               "e.g. --set tasks.0.objective.hinge_deg=60")])
    segments: list[tuple[str | int, int]] = []
    pos = 0
    expect_element = True
    while pos < len(path_text):
        if path_text[pos] == "." and not expect_element:
            pos += 1
            expect_element = True
            continue
        match = _SEGMENT.match(path_text, pos)
        if match is None or (match.group(2) is not None and not expect_element):
            raise SpecError([_diag(label, pos + 1, f"malformed override path '{path_text}'",
                                   "write keys separated by dots, list items by index: "
                                   "tasks.0.objective.hinge_deg")])
        if match.group(1) is not None:
            element: str | int = int(match.group(1))
        else:
            token = match.group(2).strip()
            element = int(token) if token.isdigit() else token
        segments.append((element, pos + 1))
        pos = match.end()
        expect_element = False
    if expect_element:
        raise SpecError([_diag(label, len(path_text) + 1,
                               f"malformed override path '{path_text}' (ends with '.')")])
    return Override(expr, tuple(segments), value_text, len(path_text) + 2)


def _shift(source_map: SourceMap, label: str, col_offset: int) -> SourceMap:
    """Relabel a value's source map to the override and shift line-1 columns."""
    def move(loc: Location) -> Location:
        return Location(label, loc.line, loc.col + col_offset if loc.line == 1 else loc.col)
    shifted = SourceMap(label)
    shifted.values = {p: move(l) for p, l in source_map.values.items()}
    shifted.keys = {p: move(l) for p, l in source_map.keys.items()}
    return shifted


def apply_override(data: dict, source_map: SourceMap, override: Override) -> None:
    """Set ``override``'s value in ``data`` (in place) and graft its source locations.

    Raises :class:`SpecError` if the path does not exist in the task-file format or the
    value is not valid YAML.
    """
    label = override.label
    try:
        value_doc = parse_yaml_text(override.value_text, label)
    except SpecError as exc:
        # Values are one line; a problem found past it (end of input) is at the end.
        raise SpecError([_diag(label, override.value_col + d.col - 1 if d.line == 1
                               else len(override.expr) + 1, d.message,
                               None if (d.hint or "").startswith("while ") else d.hint)
                         for d in exc.diagnostics])

    node: Any = data
    walked: list[str | int] = []
    for depth, (element, col) in enumerate(override.segments):
        last = depth == len(override.segments) - 1
        shape = shape_at(tuple(walked), data)
        where = format_yaml_path(walked) or "the top level"
        if isinstance(node, list):
            if not isinstance(element, int):
                raise SpecError([_diag(label, col, f"'{where}' is a list; expected an index, "
                                       f"got '{element}'",
                                       f"valid indices: 0..{len(node) - 1}" if node else
                                       "the list is empty", tuple(walked))])
            if not 0 <= element < len(node):
                raise SpecError([_diag(label, col, f"index {element} is out of range for "
                                       f"'{where}' ({len(node)} item(s))",
                                       f"valid indices: 0..{len(node) - 1}" if node else
                                       "the list is empty", tuple(walked))])
        elif isinstance(node, dict):
            if shape is not None and shape.kind == "model":
                known = shape.field_names()
                if element not in known:
                    raise SpecError([_diag(label, col, f"unknown key '{element}' in {where}",
                                           did_you_mean(element, known), tuple(walked))])
            elif shape is not None and shape.kind == "dict" and not isinstance(element, str):
                raise SpecError([_diag(label, col, f"'{where}' maps names; '{element}' is "
                                       "not a name", did_you_mean(str(element), node),
                                       tuple(walked))])
            if element not in node and not last:
                node[element] = {}
        else:
            raise SpecError([_diag(label, col, f"cannot go into '{where}': it holds "
                                   f"a single value, not a mapping or list", None,
                                   tuple(walked))])
        if last:
            node[element] = value_doc.data
        else:
            node = node[element]
        walked.append(element)

    key_loc = Location(label, 1, override.segments[-1][1])
    source_map.graft(override.path, _shift(value_doc.source_map, label, override.value_col - 1),
                     key_loc)


def apply_overrides(data: dict, source_map: SourceMap,
                    expressions: Sequence[str]) -> list[Diagnostic]:
    """Apply every ``--set`` expression in order; return the diagnostics of those that
    could not be applied (the others are applied even if one fails)."""
    problems: list[Diagnostic] = []
    for expr in expressions:
        try:
            apply_override(data, source_map, parse_override(expr))
        except SpecError as exc:
            problems.extend(exc.diagnostics)
    return problems

"""Turn pydantic validation errors into located :class:`Diagnostic` records.

Pydantic reports an error at a ``loc`` such as ``("objects", "cart", "cart", "sim",
"mas_kg")`` (the second ``"cart"`` is the discriminator tag). We map it back onto the
YAML data path (``objects.cart.sim.mas_kg``), look up its line/column in the source map
(unknown keys at the key, missing keys at the parent mapping, everything else at the
value), and rewrite the message so it names the key and what was found.
"""

from __future__ import annotations

import difflib
import re
from typing import Any

from pydantic import ValidationError

from csgc.spec.diagnostics import Diagnostic, did_you_mean, format_yaml_path
from csgc.spec.model_paths import known_keys_at
from csgc.spec.yaml_source import SourceMap

_QUOTED = re.compile(r"'([^']*)'")


def data_path(loc: tuple[Any, ...], data: Any) -> tuple[tuple[str | int, ...], str | None]:
    """Map a pydantic ``loc`` onto a path in ``data``.

    Returns the path and, for an error about a mapping key itself (pydantic's
    ``[key]`` element), the marker ``"key"``; else None.
    """
    path: list[str | int] = []
    node = data
    for element in loc:
        if element == "[key]":
            return tuple(path), "key"
        if isinstance(node, dict):
            if element in node:
                path.append(element)
                node = node[element]
                continue
            if node.get("kind") == element and isinstance(element, str):
                continue  # discriminator tag inserted by pydantic
            path.append(element)
            node = None
            continue
        if isinstance(node, list) and isinstance(element, int) and 0 <= element < len(node):
            path.append(element)
            node = node[element]
            continue
        if isinstance(element, str) and element.startswith(("function-", "tagged-union[")):
            continue
        path.append(element)
        node = None
    return tuple(path), None


def describe_value(value: Any) -> str:
    """Short description of a YAML value for messages (``the string 'abc'``, ``a list``)."""
    if value is None:
        return "null"
    if isinstance(value, bool):
        return f"the boolean {str(value).lower()}"
    if isinstance(value, str):
        text = value if len(value) <= 40 else value[:37] + "..."
        return f"the string {text!r}"
    if isinstance(value, (int, float)):
        return f"{value!r}"
    if isinstance(value, (list, tuple)):
        return f"a list of {len(value)} item(s)"
    if isinstance(value, dict):
        return "a mapping"
    return f"a {type(value).__name__}"


def _is_number(text: str) -> bool:
    try:
        float(text)
    except ValueError:
        return False
    return True


def _quoted(value: Any) -> str:
    """``'abc'`` for strings, else :func:`describe_value`."""
    if isinstance(value, str):
        return repr(value if len(value) <= 40 else value[:37] + "...")
    return describe_value(value)


def _field_label(path: tuple[str | int, ...]) -> str:
    for element in reversed(path):
        if isinstance(element, str):
            return element
    return "value"


def _value_at(path: tuple[str | int, ...], data: Any) -> tuple[bool, Any]:
    node = data
    for element in path:
        if isinstance(node, dict) and element in node:
            node = node[element]
        elif isinstance(node, list) and isinstance(element, int) and 0 <= element < len(node):
            node = node[element]
        else:
            return False, None
    return True, node


def _lower_first(text: str) -> str:
    return text[:1].lower() + text[1:] if text else text


def diagnostics_from_validation_error(error: ValidationError, data: Any,
                                      source_map: SourceMap) -> list[Diagnostic]:
    """One :class:`Diagnostic` per pydantic error, located in the YAML source."""
    errors = error.errors(include_url=False)
    # An unknown key that is a typo of a missing required key ("objetive") is reported
    # once, as the unknown key with its did-you-mean hint, not also as "missing".
    extra_by_parent: dict[tuple, list[str]] = {}
    for err in errors:
        if err["type"] == "extra_forbidden":
            path, _ = data_path(tuple(err["loc"]), data)
            if path and isinstance(path[-1], str):
                extra_by_parent.setdefault(path[:-1], []).append(path[-1])
    out: list[Diagnostic] = []
    for err in errors:
        if err["type"] == "missing":
            path, _ = data_path(tuple(err["loc"]), data)
            extras = extra_by_parent.get(path[:-1], [])
            if path and isinstance(path[-1], str) and difflib.get_close_matches(
                    path[-1], extras, n=1, cutoff=0.6):
                continue
        out.append(_one(err, data, source_map))
    return out


def _one(err: dict[str, Any], data: Any, source_map: SourceMap) -> Diagnostic:
    kind = err["type"]
    ctx = err.get("ctx") or {}
    path, marker = data_path(tuple(err["loc"]), data)
    label = _field_label(path)
    hint: str | None = None
    value = err.get("input")

    if marker == "key":
        loc = source_map.locate_key(path)
        message = f"invalid name {_quoted(path[-1] if path else value)}"
        hint = "names use letters, digits, '-' and '_', and start with a letter or digit"
        return Diagnostic("error", loc.file, loc.line, loc.col, format_yaml_path(path),
                          message, hint)

    if kind == "extra_forbidden":
        loc = source_map.locate_key(path)
        parent = path[:-1]
        key = path[-1] if path else value
        where = format_yaml_path(parent) or "the top level"
        message = f"unknown key '{key}' in {where}"
        hint = did_you_mean(key, known_keys_at(parent, data))
    elif kind == "missing":
        parent = path[:-1]
        loc = source_map.locate(parent)
        present, parent_value = _value_at(parent, data)
        if present and isinstance(parent_value, list) and isinstance(path[-1], int):
            message = (f"'{_field_label(parent)}' needs more items: item [{path[-1]}] is "
                       f"missing (got {len(parent_value)})")
            hint = "write three numbers [x, y, z]" if len(parent_value) < 3 else None
            path = parent
        else:
            where = format_yaml_path(parent) or "the top level"
            message = f"missing required key '{path[-1]}' in {where}"
    elif kind == "too_long" and isinstance(value, (list, tuple)):
        loc = source_map.locate(path)
        message = f"'{label}' has too many items: {len(value)}, expected at most " \
                  f"{ctx.get('max_length', '?')}"
    elif kind == "literal_error":
        loc = source_map.locate(path)
        expected = _QUOTED.findall(str(ctx.get("expected", ""))) or [
            s.strip() for s in str(ctx.get("expected", "")).split(" or ")]
        message = f"invalid {label} {_quoted(value)}; expected {ctx.get('expected')}"
        hint = did_you_mean(value, expected) if isinstance(value, str) and \
            value not in expected else None
    elif kind == "union_tag_invalid":
        loc = source_map.locate(path + ("kind",))
        expected = _QUOTED.findall(str(ctx.get("expected_tags", "")))
        message = f"unknown kind {_quoted(ctx.get('tag'))}"
        hint = did_you_mean(ctx.get("tag"), expected)
        path = path + ("kind",)
    elif kind == "union_tag_not_found":
        loc = source_map.locate(path)
        message = f"missing required key 'kind' in {format_yaml_path(path) or 'the top level'}"
        hint = None
    elif kind == "tuple_type":
        loc = source_map.locate(path)
        message = f"{label}: expected a list of numbers, got {describe_value(value)}"
        hint = "write e.g. [1.0, 0.0, 0.0]"
    elif kind.endswith("_type") or kind.endswith("_parsing"):
        loc = source_map.locate(path)
        message = f"{label}: {_lower_first(err['msg'])}, got {describe_value(value)}"
        if kind in ("float_type", "int_type") and isinstance(value, str) and _is_number(value):
            hint = ("YAML reads an exponent without a decimal point and sign as text: "
                    "write 1.0e-5, not 1e-5") if "e" in value.lower() else \
                "write the number without quotes"
    elif kind in ("greater_than", "greater_than_equal", "less_than", "less_than_equal",
                  "finite_number", "string_too_short", "string_too_long",
                  "string_pattern_mismatch", "too_short"):
        loc = source_map.locate(path)
        message = f"{label}: {_lower_first(err['msg'])}, got {describe_value(value)}"
        if kind == "string_pattern_mismatch":
            message = f"invalid name {_quoted(value)}"
            hint = "names use letters, digits, '-' and '_', and start with a letter or digit"
    else:
        loc = source_map.locate(path)
        msg = str(err["msg"])
        for prefix in ("Value error, ", "Assertion failed, "):
            if msg.startswith(prefix):
                msg = msg[len(prefix):]
        message = msg
    return Diagnostic("error", loc.file, loc.line, loc.col, format_yaml_path(path), message,
                      hint)

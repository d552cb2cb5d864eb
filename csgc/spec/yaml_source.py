"""Safe YAML loading that remembers where every node came from.

:func:`load_yaml_file` reads a task file and returns plain Python data (dicts, lists,
scalars) plus a :class:`SourceMap` from YAML paths (``("tasks", 1, "type")``) to
1-based line/column. Safety is that of ``yaml.safe_load`` (only the YAML core schema
types; ``!!python/...`` tags are refused), and more:

* the data is built from the parser's event stream with an explicit stack, never by
  recursion, so deep nesting cannot blow the Python stack; nesting is capped anyway;
* aliases are copied (so later ``--set`` edits never alias two places) and the copies
  are counted against the document's own size: a document may expand to at most
  :data:`ALIAS_EXPANSION_PER_NODE` copied nodes per node written plus
  :data:`MAX_ALIAS_EXPANSION`, so an honest file whose hundreds of tasks share parts
  through anchors loads, while a "billion laughs" document (a few lines that would
  expand a thousandfold) stops after about that many copies, in milliseconds;
* duplicate mapping keys are an error (reported at the second key), as are merge keys
  (``<<``), complex keys, unknown tags and multi-document streams;
* the file is size-capped, must be UTF-8 text without NUL bytes or control characters,
  must not be empty, and its top level must be a mapping.

Every problem is raised as :class:`~csgc.spec.diagnostics.SpecError` with a located
:class:`~csgc.spec.diagnostics.Diagnostic`, never as a YAML or OS exception.
"""

from __future__ import annotations

import copy
import os
import re
from collections.abc import Iterator
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, NamedTuple

import yaml
import yaml.constructor
import yaml.events as ev
import yaml.resolver

from csgc.spec.diagnostics import Diagnostic, SpecError, YamlPath, format_yaml_path

MAX_FILE_BYTES = 2 * 1024 * 1024
"""Largest task file accepted, in bytes (2 MiB)."""

MAX_DEPTH = 64
"""Deepest nesting of mappings/sequences accepted."""

MAX_ALIAS_EXPANSION = 10_000
"""YAML nodes that aliases may always copy in one document, whatever its size (the
constant of the alias-bomb guard)."""

ALIAS_EXPANSION_PER_NODE = 20
"""Further nodes aliases may copy per node written in the document (the factor of the
alias-bomb guard): a task that takes its ``primitives:`` and ``objective:`` from anchors
writes about 8 nodes and copies about 10; a bomb copies thousands per node written."""

MAX_ANCHORS = 1_000
"""Most anchors in one document."""

MAX_NODES = 50_000
"""Most YAML nodes (keys and values) in one document; a hand-written task file has a few
hundred. Parsing costs about 10 us per node, so the cap keeps any file under ~0.5 s."""


@dataclass(frozen=True)
class YamlLimits:
    """Caps that keep hostile input cheap. Raise them for large generated files
    (e.g. ``YamlLimits(max_nodes=500_000)`` for a 10,000-task benchmark)."""

    max_bytes: int = MAX_FILE_BYTES
    max_depth: int = MAX_DEPTH
    max_alias_expansion: int = MAX_ALIAS_EXPANSION
    alias_expansion_per_node: int = ALIAS_EXPANSION_PER_NODE
    max_nodes: int = MAX_NODES

    def alias_budget(self, written: int) -> int:
        """Most nodes aliases may copy once ``written`` nodes of the document were read:
        ``alias_expansion_per_node * written + max_alias_expansion``."""
        return self.alias_expansion_per_node * written + self.max_alias_expansion


DEFAULT_LIMITS = YamlLimits()

_MERGE_TAG = "tag:yaml.org,2002:merge"
_MAP_TAGS = {None, "!", "tag:yaml.org,2002:map"}
_SEQ_TAGS = {None, "!", "tag:yaml.org,2002:seq"}

# YAML 1.1 printable characters (as PyYAML's reader checks them), negated.
_NON_PRINTABLE = re.compile(
    "[^\x09\x0a\x0d\x20-\x7e\x85\xa0-\ud7ff\ue000-\ufffd\U00010000-\U0010ffff]"
)


class Location(NamedTuple):
    """Where a node starts: ``file`` as named by the caller, 1-based ``line`` and ``col``."""

    file: str
    line: int
    col: int


@dataclass
class SourceMap:
    """YAML path -> :class:`Location` of the node's value, and of its mapping key.

    ``values[("tasks", 0, "name")]`` is where the value ``push-cart`` starts;
    ``keys[("tasks", 0, "name")]`` is where the key ``name`` starts. The root is ``()``.
    """

    file: str
    values: dict[YamlPath, Location] = field(default_factory=dict)
    keys: dict[YamlPath, Location] = field(default_factory=dict)

    def locate(self, path: YamlPath) -> Location:
        """Location of the value at ``path``, or of its nearest existing ancestor."""
        path = tuple(path)
        while path:
            loc = self.values.get(path)
            if loc is not None:
                return loc
            path = path[:-1]
        return self.values.get((), Location(self.file, 1, 1))

    def locate_key(self, path: YamlPath) -> Location:
        """Location of the mapping key of ``path`` (falls back to :meth:`locate`)."""
        loc = self.keys.get(tuple(path))
        return loc if loc is not None else self.locate(path)

    def graft(self, prefix: YamlPath, other: SourceMap, key_location: Location | None) -> None:
        """Replace the subtree at ``prefix`` by ``other`` (whose paths are relative)."""
        prefix = tuple(prefix)
        n = len(prefix)
        for table in (self.values, self.keys):
            for path in [p for p in table if p[:n] == prefix and len(p) >= n]:
                if table is self.keys and path == prefix:
                    continue
                del table[path]
        for path, loc in other.values.items():
            self.values[prefix + path] = loc
        for path, loc in other.keys.items():
            if path:
                self.keys[prefix + path] = loc
        if key_location is not None and prefix:
            self.keys[prefix] = key_location


@dataclass
class YamlDocument:
    """A parsed YAML document: plain ``data`` and where each of its nodes came from."""

    data: Any
    source_map: SourceMap


def _error(file: str, line: int, col: int, message: str, hint: str | None = None,
           path: YamlPath = ()) -> SpecError:
    return SpecError(
        [Diagnostic("error", file, max(1, line), max(1, col), format_yaml_path(path), message,
                    hint)]
    )


def _line_col_of_offset(text: str, offset: int) -> tuple[int, int]:
    """1-based line and column of character ``offset`` in ``text``."""
    line = text.count("\n", 0, offset) + 1
    col = offset - (text.rfind("\n", 0, offset) + 1) + 1
    return line, col


def _short_tag(tag: str) -> str:
    prefix = "tag:yaml.org,2002:"
    return "!!" + tag[len(prefix):] if tag.startswith(prefix) else tag


def _char_at(text: str, loc: Location) -> str:
    """The character at a 1-based line/column of ``text`` ('' when out of range)."""
    lines = text.split("\n", loc.line)
    if loc.line - 1 >= len(lines):
        return ""
    line = lines[loc.line - 1]
    return line[loc.col - 1] if 0 < loc.col <= len(line) else ""


def _mark_location(file: str, mark: Any) -> Location:
    if mark is None:
        return Location(file, 1, 1)
    return Location(file, int(mark.line) + 1, int(mark.column) + 1)


def read_task_text(path: str | os.PathLike[str], *, max_bytes: int = MAX_FILE_BYTES,
                   display_name: str | None = None) -> str:
    """Read a file as UTF-8 YAML text, refusing what is not a readable text file.

    Raises :class:`SpecError` for a missing path, a directory, an unreadable or oversized
    file, NUL bytes (binary), invalid UTF-8 and disallowed control characters.
    """
    name = display_name if display_name is not None else os.fspath(path)
    p = Path(path)
    try:
        st = p.stat()
    except FileNotFoundError:
        raise _error(name, 1, 1, "no such file", "check the path; task files live in tasks/")
    except OSError as exc:
        raise _error(name, 1, 1, f"cannot read file: {exc.strerror or exc}")
    if p.is_dir():
        raise _error(name, 1, 1, "is a directory, not a task file",
                     "pass a .yaml file (e.g. tasks/paper-experiment.yaml)")
    if not p.is_file():
        raise _error(name, 1, 1, "not a regular file")
    if st.st_size > max_bytes:
        raise _error(name, 1, 1, f"file is too large ({st.st_size} bytes; the limit is "
                     f"{max_bytes} bytes)", "split the tasks over several files")
    try:
        with open(p, "rb") as fh:
            raw = fh.read(max_bytes + 1)
    except OSError as exc:
        raise _error(name, 1, 1, f"cannot read file: {exc.strerror or exc}")
    if len(raw) > max_bytes:
        raise _error(name, 1, 1, f"file is too large (more than {max_bytes} bytes)",
                     "split the tasks over several files")
    return decode_task_bytes(raw, name)


def decode_task_bytes(raw: bytes, name: str) -> str:
    """Decode ``raw`` as UTF-8 (an optional BOM is dropped) and check it is YAML text."""
    nul = raw.find(b"\x00")
    if nul >= 0:
        prefix = raw[:nul].decode("utf-8", errors="replace")
        line, col = _line_col_of_offset(prefix, len(prefix))
        raise _error(name, line, col, "binary data (NUL byte) in a task file",
                     "task files are UTF-8 text")
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError as exc:
        prefix = raw[: exc.start].decode("utf-8", errors="replace")
        line, col = _line_col_of_offset(prefix, len(prefix))
        raise _error(name, line, col,
                     f"invalid UTF-8 byte 0x{raw[exc.start]:02x}",
                     "save the file as UTF-8")
    if text.startswith("\ufeff"):
        text = text[1:]
    bad = _NON_PRINTABLE.search(text)
    if bad is not None:
        line, col = _line_col_of_offset(text, bad.start())
        raise _error(name, line, col,
                     f"control character U+{ord(bad.group()):04X} is not allowed in YAML",
                     "remove it; tabs, newlines and printable text are allowed")
    return text


def _event_stream(text: str) -> Iterator[Any]:
    """YAML parser events for ``text`` (libyaml when available, else pure Python)."""
    loader_cls = getattr(yaml, "CSafeLoader", None) or yaml.SafeLoader
    parser = loader_cls(text)
    try:
        while True:
            event = parser.get_event()
            if event is None:
                return
            yield event
            if isinstance(event, ev.StreamEndEvent):
                return
    finally:
        parser.dispose()


@dataclass
class _Frame:
    kind: str  # "map" or "seq"
    container: Any
    path: YamlPath
    anchor: str | None
    entry_start: int
    pending_key: tuple[Any, Location] | None = None
    seen_keys: dict[Any, Location] = field(default_factory=dict)


class _Builder:
    """Builds plain data and a source map from parser events, without recursion."""

    def __init__(self, file: str, limits: YamlLimits):
        self.file = file
        self.max_depth = limits.max_depth
        self.limits = limits
        self.max_nodes = limits.max_nodes
        self.resolver = yaml.resolver.Resolver()
        self.constructor = yaml.constructor.SafeConstructor()
        self.stack: list[_Frame] = []
        # Entries in document order: (path, location, is_key); subtrees are contiguous.
        self.entries: list[tuple[YamlPath, Location, bool]] = []
        self.anchors: dict[str, tuple[Any, YamlPath, int, int]] = {}
        self.expanded = 0  # nodes copied by aliases
        self.written = 0  # nodes as written (scalars, keys, collections, aliases)
        self.root: Any = None
        self.root_set = False
        self.documents = 0

    # -- helpers ---------------------------------------------------------------------
    def fail(self, loc: Location, message: str, hint: str | None = None,
             path: YamlPath = ()) -> SpecError:
        return _error(self.file, loc.line, loc.col, message, hint, path)

    def _child_path(self, loc: Location) -> YamlPath:
        """Path a new value gets in the current container (or () at the root)."""
        if len(self.entries) >= self.max_nodes:
            raise self.fail(loc, f"the document has more than {self.max_nodes} nodes",
                            "split the tasks over several files")
        if not self.stack:
            return ()
        top = self.stack[-1]
        if top.kind == "seq":
            return top.path + (len(top.container),)
        if top.pending_key is None:
            raise self.fail(loc, "mapping keys must be plain scalars (no lists, mappings or "
                            "aliases as keys)", path=top.path)
        return top.path + (top.pending_key[0],)

    def _place(self, value: Any, path: YamlPath, loc: Location) -> None:
        """Put a finished value into its parent container."""
        if not self.stack:
            self.root = value
            self.root_set = True
            return
        top = self.stack[-1]
        if top.kind == "seq":
            top.container.append(value)
        else:
            assert top.pending_key is not None
            top.container[top.pending_key[0]] = value
            top.pending_key = None

    def _register_anchor(self, anchor: str | None, value: Any, path: YamlPath, start: int,
                         loc: Location) -> None:
        if anchor is None:
            return
        if len(self.anchors) >= MAX_ANCHORS:
            raise self.fail(loc, f"too many anchors (more than {MAX_ANCHORS})")
        self.anchors[anchor] = (value, path, start, len(self.entries))

    # -- events ----------------------------------------------------------------------
    def scalar(self, event: Any) -> None:
        loc = _mark_location(self.file, event.start_mark)
        tag = event.tag
        if tag is None or tag == "!":
            tag = self.resolver.resolve(yaml.ScalarNode, event.value, event.implicit)
        top = self.stack[-1] if self.stack else None
        is_key = top is not None and top.kind == "map" and top.pending_key is None
        if tag == _MERGE_TAG and is_key:
            raise self.fail(loc, "YAML merge keys ('<<') are not supported",
                            "write the keys out (anchors and aliases of whole values work)",
                            top.path if top else ())
        constructor = self.constructor.yaml_constructors.get(tag)
        if constructor is None:
            raise self.fail(loc, f"unsupported YAML tag '{_short_tag(tag)}'",
                            "use plain YAML values (strings, numbers, booleans, lists, "
                            "mappings)", top.path if top else ())
        node = yaml.ScalarNode(tag, event.value, event.start_mark, event.end_mark, event.style)
        try:
            value = constructor(self.constructor, node)
        except yaml.YAMLError as exc:
            raise self.fail(loc, f"invalid value {event.value!r}: "
                            f"{getattr(exc, 'problem', None) or exc}")
        except (ValueError, OverflowError, TypeError) as exc:
            raise self.fail(loc, f"invalid value {event.value[:40]!r}: {exc}")
        except Exception:  # noqa: BLE001 - PyYAML's constructors fail in odd ways
            # e.g. '!!timestamp x' (AttributeError inside PyYAML): a value its tag refuses
            raise self.fail(loc, f"invalid {_short_tag(tag)} value {event.value[:40]!r}",
                            "remove the tag, or write a value of that type")
        if is_key:
            assert top is not None
            try:
                hash(value)
            except TypeError:
                raise self.fail(loc, "mapping keys must be plain scalars", path=top.path)
            key_path = top.path + (value,)
            previous = top.seen_keys.get(value)
            if previous is not None:
                raise self.fail(loc, f"duplicate key '{value}' (first defined at line "
                                f"{previous.line}, column {previous.col})",
                                "each key may appear once in a mapping; remove or rename one",
                                key_path)
            top.seen_keys[value] = loc
            top.pending_key = (value, loc)
            self.entries.append((key_path, loc, True))
            self.written += 1
            return
        path = self._child_path(loc)
        self.entries.append((path, loc, False))
        self.written += 1
        start = len(self.entries) - 1
        self._place(value, path, loc)
        self._register_anchor(event.anchor, value, path, start, loc)

    def start_collection(self, event: Any, kind: str) -> None:
        loc = _mark_location(self.file, event.start_mark)
        allowed = _MAP_TAGS if kind == "map" else _SEQ_TAGS
        if event.tag not in allowed:
            raise self.fail(loc, f"unsupported YAML tag '{_short_tag(event.tag)}'",
                            "use plain YAML mappings and lists")
        path = self._child_path(loc)
        if len(self.stack) >= self.max_depth:
            raise self.fail(loc, f"nesting is deeper than {self.max_depth} levels",
                            "task files need only a few levels; is this file generated?")
        self.entries.append((path, loc, False))
        self.written += 1
        container: Any = {} if kind == "map" else []
        self.stack.append(_Frame(kind, container, path, event.anchor, len(self.entries) - 1))

    def end_collection(self, event: Any) -> None:
        frame = self.stack.pop()
        loc = self.entries[frame.entry_start][1]
        self._place(frame.container, frame.path, loc)
        self._register_anchor(frame.anchor, frame.container, frame.path, frame.entry_start, loc)

    def alias(self, event: Any) -> None:
        loc = _mark_location(self.file, event.start_mark)
        top = self.stack[-1] if self.stack else None
        if top is not None and top.kind == "map" and top.pending_key is None:
            raise self.fail(loc, "aliases cannot be used as mapping keys", path=top.path)
        anchored = self.anchors.get(event.anchor)
        if anchored is None:
            raise self.fail(loc, f"alias '*{event.anchor}' names no anchor defined before it",
                            "define '&name' before using '*name' (recursive aliases are not "
                            "allowed)")
        value, anchor_path, start, end = anchored
        size = end - start
        self.written += 1  # the alias itself
        self.expanded += size
        budget = self.limits.alias_budget(self.written)
        if self.expanded > budget:  # checked before copying: a bomb never gets built
            raise self.fail(
                loc, f"aliases expand to more than {budget} nodes "
                f"({self.limits.alias_expansion_per_node} per node of the {self.written} "
                f"written + {self.limits.max_alias_expansion}; alias bomb?)",
                "write the data out or use fewer aliases")
        path = self._child_path(loc)
        n = len(anchor_path)
        self.entries.append((path, loc, False))  # the alias itself, then the copied nodes
        for sub_path, sub_loc, is_key in self.entries[start + 1:end]:
            self.entries.append((path + sub_path[n:], sub_loc, is_key))
        self._place(copy.deepcopy(value), path, loc)

    def document_start(self, event: Any) -> None:
        self.documents += 1
        if self.documents > 1:
            loc = _mark_location(self.file, event.start_mark)
            raise self.fail(loc, "more than one YAML document in the file ('---')",
                            "a task file holds one document; remove the extra '---'")


def parse_yaml_text(text: str, file: str, limits: YamlLimits = DEFAULT_LIMITS) -> YamlDocument:
    """Parse YAML ``text`` (named ``file`` in diagnostics) into data and a source map.

    An empty document gives ``data=None``. Raises :class:`SpecError` on any problem.
    """
    builder = _Builder(file, limits)
    try:
        for event in _event_stream(text):
            if isinstance(event, ev.ScalarEvent):
                builder.scalar(event)
            elif isinstance(event, ev.MappingStartEvent):
                builder.start_collection(event, "map")
            elif isinstance(event, ev.SequenceStartEvent):
                builder.start_collection(event, "seq")
            elif isinstance(event, (ev.MappingEndEvent, ev.SequenceEndEvent)):
                builder.end_collection(event)
            elif isinstance(event, ev.AliasEvent):
                builder.alias(event)
            elif isinstance(event, ev.DocumentStartEvent):
                builder.document_start(event)
    except yaml.MarkedYAMLError as exc:
        mark = exc.problem_mark or exc.context_mark
        loc = _mark_location(file, mark)
        problem = (exc.problem or "invalid YAML").strip()
        hint = None
        if exc.context and exc.context_mark is not None and exc.context_mark is not mark:
            ctx = _mark_location(file, exc.context_mark)
            hint = f"{exc.context} at line {ctx.line}, column {ctx.col}"
        if _char_at(text, loc) == "\t" or "'\\t'" in problem:
            hint = "indent with spaces; YAML does not allow tabs for indentation"
        if "nesting depth" in problem:  # newer libyaml caps nesting before we see it
            raise _error(file, loc.line, loc.col,
                         f"nesting is deeper than {limits.max_depth} levels",
                         "task files need only a few levels; is this file generated?")
        raise _error(file, loc.line, loc.col, f"YAML syntax error: {problem}", hint)
    except yaml.YAMLError as exc:  # reader errors and other unmarked problems
        raise _error(file, 1, 1, f"YAML error: {exc}")
    except RecursionError:  # pragma: no cover - the builder does not recurse
        raise _error(file, 1, 1, "YAML nesting is too deep")
    source_map = SourceMap(file)
    for path, loc, is_key in builder.entries:
        (source_map.keys if is_key else source_map.values)[path] = loc
    return YamlDocument(builder.root if builder.root_set else None, source_map)


def parse_task_document(text: str, name: str,
                        limits: YamlLimits = DEFAULT_LIMITS) -> YamlDocument:
    """Parse task-file text whose top level must be a non-empty mapping."""
    if not text.strip():
        raise _error(name, 1, 1, "file is empty", "a task file starts with 'csgc: 1'")
    doc = parse_yaml_text(text, name, limits)
    if doc.data is None:
        raise _error(name, 1, 1, "file has no content (only comments or an empty document)",
                     "a task file starts with 'csgc: 1'")
    if not isinstance(doc.data, dict):
        loc = doc.source_map.locate(())
        kind = "a list" if isinstance(doc.data, list) else f"a {type(doc.data).__name__} value"
        raise _error(name, loc.line, loc.col,
                     f"the top level of a task file must be a mapping, not {kind}",
                     "start with 'csgc: 1', then 'robot:', 'objects:' and 'tasks:'")
    return doc


def load_yaml_file(path: str | os.PathLike[str], *, display_name: str | None = None,
                   limits: YamlLimits = DEFAULT_LIMITS) -> YamlDocument:
    """Read and parse a task file whose top level must be a mapping.

    ``display_name`` is how diagnostics name the file (default: ``path`` as given).
    Raises :class:`SpecError` for every problem listed in the module docstring.
    """
    name = display_name if display_name is not None else os.fspath(path)
    text = read_task_text(path, max_bytes=limits.max_bytes, display_name=name)
    return parse_task_document(text, name, limits)

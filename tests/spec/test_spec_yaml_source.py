"""Safe YAML loading with locations, and its hostile-input guards."""

from __future__ import annotations

import time
from pathlib import Path

import pytest

from csgc.spec import SpecError, load_task_bytes
from csgc.spec.yaml_source import (
    MAX_DEPTH,
    Location,
    YamlLimits,
    load_yaml_file,
    parse_yaml_text,
)


def one_error(text: str, **kwargs) -> tuple[int, int, str]:
    with pytest.raises(SpecError) as info:
        parse_yaml_text(text, "f.yaml", **kwargs)
    (d,) = info.value.diagnostics
    return d.line, d.col, d.message


def test_data_is_plain_and_every_node_is_located():
    text = "a: 1\nb:\n  - x\n  - {c: [1.5, true, null]}\nd: 'q'\n"
    doc = parse_yaml_text(text, "f.yaml")
    assert doc.data == {"a": 1, "b": ["x", {"c": [1.5, True, None]}], "d": "q"}
    values = {p: (loc.line, loc.col) for p, loc in doc.source_map.values.items()}
    assert values == {
        (): (1, 1), ("a",): (1, 4), ("b",): (3, 3), ("b", 0): (3, 5), ("b", 1): (4, 5),
        ("b", 1, "c"): (4, 9), ("b", 1, "c", 0): (4, 10), ("b", 1, "c", 1): (4, 15),
        ("b", 1, "c", 2): (4, 21), ("d",): (5, 4),
    }
    keys = {p: (loc.line, loc.col) for p, loc in doc.source_map.keys.items()}
    assert keys == {("a",): (1, 1), ("b",): (2, 1), ("b", 1, "c"): (4, 6), ("d",): (5, 1)}


def test_locate_falls_back_to_the_nearest_ancestor():
    doc = parse_yaml_text("a:\n  b: 1\n", "f.yaml")
    assert doc.source_map.locate(("a", "b", "c", 3)) == Location("f.yaml", 2, 6)
    assert doc.source_map.locate(("zzz",)) == Location("f.yaml", 1, 1)  # the root mapping


def test_aliases_are_copied_not_shared():
    doc = parse_yaml_text("a: &p {x: [1, 2]}\nb: *p\n", "f.yaml")
    assert doc.data["a"] == doc.data["b"]
    doc.data["b"]["x"].append(3)
    assert doc.data["a"]["x"] == [1, 2]
    # The alias node is located at the alias, its copied children at the anchor.
    assert doc.source_map.values[("b",)] == Location("f.yaml", 2, 4)
    assert doc.source_map.values[("b", "x", 0)] == Location("f.yaml", 1, 12)


def test_duplicate_keys_are_reported_at_the_second_key():
    assert one_error("a: 1\nb: 2\na: 3\n") == (
        3, 1, "duplicate key 'a' (first defined at line 1, column 1)")
    # Equal after typing: 1 and 1.0 are the same key.
    assert one_error("{1: a, 1.0: b}")[:2] == (1, 8)


@pytest.mark.parametrize("text, message", [
    ("a: !!python/object/apply:os.system ['ls']\n", "unsupported YAML tag"),
    ("a: !!python/name:os.system x\n", "unsupported YAML tag"),
    ("a: !custom 1\n", "unsupported YAML tag"),
    ("a: !!set {x}\n", "unsupported YAML tag"),
    ("b: &x {c: 1}\na:\n  <<: *x\n", "merge keys"),
    ("? [a, b]\n: 1\n", "mapping keys must be plain scalars"),
    ("a: &x [*x]\n", "names no anchor"),
    ("a: *nothing\n", "names no anchor"),
    ("a: 1\n---\nb: 2\n", "more than one YAML document"),
    ("a: [1, 2\n", "YAML syntax error"),
    ("a: 1\n b: 2\n", "YAML syntax error"),
    ("a: 2021-02-30\n", "invalid value"),
    ("a: !!timestamp x\n", "invalid !!timestamp value 'x'"),  # AttributeError in PyYAML
    ("a: !!timestamp 2021-13-45\n", "invalid value"),
    ("a: !!int 12x\n", "invalid"),
    ("a: !!float abc\n", "invalid"),
])
def test_unsafe_or_broken_yaml_is_a_clean_error(text: str, message: str):
    line, col, msg = one_error(text)
    assert message in msg and line >= 1 and col >= 1


def test_billion_laughs_stops_fast():
    text = 'l0: &l0 ["lol", "lol", "lol", "lol", "lol", "lol", "lol", "lol", "lol"]\n'
    for i in range(1, 12):
        text += f"l{i}: &l{i} [" + ", ".join([f"*l{i - 1}"] * 9) + "]\n"
    start = time.process_time()
    line, _, message = one_error(text)
    assert time.process_time() - start < 0.5
    assert "alias bomb" in message and line <= 6


def _shared_task_file(n_tasks: int) -> str:
    """A task file of ``n_tasks`` tasks that share primitives and objective by anchors."""
    head = (
        "csgc: 1\nrobot: hrp2box\nobjects:\n"
        "  cart: {kind: cart, pose: {xyz: [1.0, 0.0, 0.0]}}\n"
        "tasks:\n"
        "  - name: t0\n    object: cart\n    primitives: &prims\n"
        "      - {type: push-pull, arms: dual, priority: 1}\n"
        "      - {type: pivot, arms: dual, priority: 2}\n"
        "    objective: &obj\n"
        "      move_by: {xyz: [0.1, 0.0, 0.0], frame: world}\n"
        "      speed_mps: 0.1\n      tolerance_m: 0.05\n      time_limit_s: 60\n"
    )
    return head + "".join(f"  - name: t{i}\n    object: cart\n    primitives: *prims\n"
                          f"    objective: *obj\n" for i in range(1, n_tasks))


@pytest.mark.parametrize("n_tasks", [500, 1200])
def test_honest_large_file_with_shared_anchors_loads(n_tasks: int):
    """Hundreds of tasks sharing primitives/objective copy > 10,000 nodes: accepted,
    because the copies stay within 20 per node written + 10,000."""
    text = _shared_task_file(n_tasks)
    doc = parse_yaml_text(text, "big.yaml")
    tasks = doc.data["tasks"]
    assert len(tasks) == n_tasks
    assert tasks[-1]["primitives"] == tasks[0]["primitives"]
    assert tasks[-1]["primitives"] is not tasks[0]["primitives"]  # copied, not shared
    # copied nodes are located at their anchor
    assert doc.source_map.values[("tasks", n_tasks - 1, "objective", "speed_mps")].line == 13
    # the fixed cap this replaces (10,000 copies whatever the size) refused the same file
    old = YamlLimits(alias_expansion_per_node=0)
    _, _, message = one_error(text, limits=old)
    assert "alias bomb" in message
    loaded = load_task_bytes(text.encode(), "big.yaml")
    assert len(loaded.model.tasks) == n_tasks


def test_alias_budget_is_relative_to_the_written_document():
    limits = YamlLimits()
    assert limits.alias_budget(0) == 10_000
    assert limits.alias_budget(1_000) == 30_000
    # a document that copies a 100-node anchor 200 times writes ~300 nodes: 20,000
    # copies are over its budget of 20 x 300 + 10,000 = 16,000
    text = "a: &a [" + ", ".join(["1"] * 99) + "]\nb: [" + ", ".join(["*a"] * 200) + "]\n"
    _, _, message = one_error(text)
    assert "alias bomb" in message and "per node of the" in message


@pytest.mark.parametrize("width, levels", [(9, 12), (2, 60), (50, 4), (1000, 2)])
def test_alias_bombs_of_every_shape_stop_fast(width: int, levels: int):
    """Billion laughs, deep doubling, wide fan-outs: refused in well under 1 s."""
    text = "l0: &l0 [" + ", ".join(["lol"] * width) + "]\n"
    for i in range(1, levels):
        text += f"l{i}: &l{i} [" + ", ".join([f"*l{i - 1}"] * width) + "]\n"
    start = time.perf_counter()
    _, _, message = one_error(text)
    assert time.perf_counter() - start < 1.0
    assert "alias bomb" in message or "more than 50000 nodes" in message


@pytest.mark.parametrize("depth", [MAX_DEPTH + 1, 10_000, 500_000])
def test_deep_nesting_is_refused_without_recursion(depth: int):
    start = time.process_time()
    _, col, message = one_error("[" * depth + "]" * depth)
    assert time.process_time() - start < 1.0
    assert "deeper than" in message
    # where the cap is noticed: our builder at the first level too many; PyYAML >= 6.0.4's
    # libyaml refuses deep flow nesting itself, a little further on
    assert MAX_DEPTH + 1 <= col <= depth


def test_nesting_at_the_cap_is_fine():
    doc = parse_yaml_text("[" * MAX_DEPTH + "]" * MAX_DEPTH, "f.yaml")
    assert isinstance(doc.data, list)


def test_node_count_is_capped_fast():
    text = "a: [" + ", ".join(["1"] * 300_000) + "]\n"
    start = time.process_time()
    _, _, message = one_error(text)
    assert time.process_time() - start < 1.0
    assert "more than 50000 nodes" in message
    # A caller that expects big generated files raises the cap.
    doc = parse_yaml_text("a: [" + ", ".join(["1"] * 60_000) + "]\n", "f.yaml",
                          YamlLimits(max_nodes=100_000))
    assert len(doc.data["a"]) == 60_000


@pytest.mark.parametrize("raw, where, message", [
    (b"csgc: 1\nrobot: \xff\xfe\n", (2, 8), "invalid UTF-8 byte 0xff"),
    (b"csgc: 1\n\x00\x01\x02", (2, 1), "binary data"),
    (b"csgc: 1\nrobot: a\x1bb\n", (2, 9), "control character U+001B"),
    (b"", (1, 1), "file is empty"),
    (b"  \n\n  ", (1, 1), "file is empty"),
    (b"# only\n# comments\n", (1, 1), "no content"),
    (b"- a\n- b\n", (1, 1), "must be a mapping, not a list"),
    (b"just a string", (1, 1), "must be a mapping, not a str value"),
])
def test_bytes_that_are_not_a_task_document(raw: bytes, where: tuple, message: str):
    with pytest.raises(SpecError) as info:
        load_task_bytes(raw, "f.yaml")
    d = info.value.diagnostics[0]
    assert (d.line, d.col) == where and message in d.message


def test_utf8_bom_and_non_ascii_text_are_fine():
    doc = parse_yaml_text("a: 'éé'\nb: 1\n", "f.yaml")
    assert doc.data == {"a": "éé", "b": 1}
    with pytest.raises(SpecError) as info:  # past the BOM we still validate as a task file
        load_task_bytes("\ufeffcsgc: 1\n".encode(), "f.yaml")
    assert all("BOM" not in d.message and "UTF-8" not in d.message
               for d in info.value.diagnostics)


def test_files_that_are_not_files(tmp_path: Path):
    with pytest.raises(SpecError, match="no such file"):
        load_yaml_file(tmp_path / "nope.yaml")
    with pytest.raises(SpecError, match="is a directory"):
        load_yaml_file(tmp_path)
    big = tmp_path / "big.yaml"
    big.write_bytes(b"a: 1\n" + b"#" * 3_000_000)
    start = time.process_time()
    with pytest.raises(SpecError, match="too large"):
        load_yaml_file(big)
    assert time.process_time() - start < 0.5
    small = tmp_path / "small.yaml"
    small.write_text("a: 1\n")
    assert load_yaml_file(small).data == {"a": 1}
    with pytest.raises(SpecError, match="too large"):
        load_yaml_file(small, limits=YamlLimits(max_bytes=3))

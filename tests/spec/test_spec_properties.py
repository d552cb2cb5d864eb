"""Property tests (hypothesis, derandomized) of the YAML source map, overrides and checks."""

from __future__ import annotations

from pathlib import Path

import pytest
import yaml
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from csgc.spec import SpecError, did_you_mean, load_task_file, load_task_text
from csgc.spec.yaml_source import parse_yaml_text

ROOT = Path(__file__).resolve().parents[2]
PAPER = ROOT / "tasks" / "paper-experiment.yaml"
SETTINGS = settings(max_examples=60, derandomize=True, deadline=None,
                    suppress_health_check=[HealthCheck.too_slow])

keys = st.text(alphabet="abcdefghijklmnopqrstuvwxyz_", min_size=1, max_size=8)
scalars = st.one_of(st.none(), st.booleans(), st.integers(-10**6, 10**6),
                    st.floats(allow_nan=False, allow_infinity=False, width=32),
                    st.text(alphabet="abc xyz-_.:#'\"é", max_size=12))
documents = st.dictionaries(keys, st.recursive(
    scalars, lambda inner: st.one_of(st.lists(inner, max_size=4),
                                     st.dictionaries(keys, inner, max_size=4)),
    max_leaves=20), min_size=1, max_size=6)


def _paths(value, prefix=()):
    yield prefix
    if isinstance(value, dict):
        for k, v in value.items():
            yield from _paths(v, prefix + (k,))
    elif isinstance(value, list):
        for i, v in enumerate(value):
            yield from _paths(v, prefix + (i,))


@SETTINGS
@given(documents, st.booleans())
def test_parsed_data_equals_dumped_data_and_every_node_is_located(data, flow):
    text = yaml.safe_dump(data, default_flow_style=flow, allow_unicode=True, sort_keys=False)
    doc = parse_yaml_text(text, "f.yaml")
    assert doc.data == data
    lines = text.splitlines()
    for path in _paths(data):
        assert path in doc.source_map.values
        loc = doc.source_map.values[path]
        assert 1 <= loc.line <= max(len(lines), 1) + 1 and loc.col >= 1
        if path and isinstance(path[-1], str):
            key = doc.source_map.keys[path]
            # The key's location points at the key's text (or its opening quote).
            at = lines[key.line - 1][key.col - 1:]
            assert at.startswith(path[-1]) or (at[:1] in "'\"" and at[1:].startswith(path[-1]))


@SETTINGS
@given(st.floats(min_value=1e-3, max_value=1e3, allow_nan=False))
def test_override_sets_exactly_the_given_number(mass):
    loaded = load_task_file(PAPER, [f"objects.basket.sim.mass_kg={mass:.17e}"])
    assert loaded.model.objects["basket"].sim.mass_kg == mass


def _shelf_file(priorities):
    types = ["push-pull", "pivot", "tumble", "lift-up"]
    prims = "\n".join(f"      - {{type: {types[i]}, arms: dual, priority: {p}}}"
                      for i, p in enumerate(priorities))
    return (
        "csgc: 1\nrobot: hrp2box\nobjects:\n  shelf: {kind: shelf, pose: {xyz: [1, 0, 0]}}\n"
        "tasks:\n  - name: move\n    object: shelf\n    primitives:\n" + prims +
        "\n    objective: {pose: {xyz: [2, 1, 0], yaw_deg: 90}}\n")


@SETTINGS
@given(st.lists(st.integers(1, 9), min_size=1, max_size=4))
def test_priorities_order_or_collide(priorities):
    text = _shelf_file(priorities)
    if len(set(priorities)) == len(priorities):
        task = load_task_text(text, "f.yaml").model.tasks[0]
        assert [p.priority for p in task.ordered_primitives()] == sorted(priorities)
    else:
        with pytest.raises(SpecError) as info:
            load_task_text(text, "f.yaml")
        collisions = [d for d in info.value.diagnostics if "collides" in d.message]
        assert len(collisions) == len(priorities) - len(set(priorities))
        for d in collisions:  # each at the colliding priority value, on its own line
            assert text.splitlines()[d.line - 1][d.col - 1:].startswith(
                d.message.split()[1])


@SETTINGS
@given(st.lists(keys, min_size=1, max_size=8, unique=True), keys)
def test_did_you_mean_only_suggests_known_names(choices, word):
    hint = did_you_mean(word, choices)
    assert hint is not None and hint.endswith(", ".join(sorted(choices)))
    if hint.startswith("did you mean '"):
        assert hint.split("'")[1] in choices
    if word in choices:
        assert hint.startswith(f"did you mean '{word}'")

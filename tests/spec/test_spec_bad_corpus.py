"""The bad-file corpus: every case gives exactly its snapshotted diagnostics, fast.

Regenerate the snapshots with ``python tests/spec/regen_snapshots.py`` (and read the diff).
"""

from __future__ import annotations

import time
from pathlib import Path

import pytest
import yaml

from csgc.spec import SpecError, load_task_file
from spec_bad_corpus import (
    BAD_DIR,
    GENERATED,
    all_cases,
    case_path,
    committed_cases,
    expected_path,
    render,
)

HOSTILE = {
    "alias-bomb", "deep-nesting", "deep-block-nesting", "huge-file", "directory",
    "missing-file", "non-utf8", "binary", "empty", "comments-only", "control-char",
    "python-tag", "yaml-syntax", "tab-indent", "multi-document", "top-level-list",
}


def test_corpus_is_large_and_complete():
    cases = committed_cases()
    assert len(cases) >= 25
    snapshots = {p.name.removesuffix(".expected.txt") for p in BAD_DIR.glob("*.expected.txt")}
    assert snapshots == set(all_cases()), "every case has a snapshot and vice versa"
    assert HOSTILE <= set(all_cases())


@pytest.mark.parametrize("name", all_cases())
def test_case_matches_snapshot(name: str, tmp_path: Path):
    path = case_path(name, tmp_path)
    start = time.process_time()
    text = render(path, name)
    elapsed = time.process_time() - start
    assert elapsed < 1.0, f"{name} took {elapsed:.3f} s"
    expected = expected_path(name).read_text(encoding="utf-8")
    if "YAML syntax error" in expected and not yaml.__with_libyaml__:
        pytest.skip("syntax-error wording is libyaml's; this PyYAML lacks libyaml")
    assert text == expected
    # Every case is invalid: at least one located error, never a success.
    assert ": error: " in text
    for line in text.splitlines():
        if not line.startswith(" "):
            file, line_no, col = line.split(":")[:3]
            assert file == f"{name}.yaml" and int(line_no) >= 1 and int(col) >= 1


@pytest.mark.parametrize("name", sorted(HOSTILE))
def test_hostile_input_raises_spec_error_quickly(name: str, tmp_path: Path):
    path = case_path(name, tmp_path)
    start = time.process_time()
    with pytest.raises(SpecError) as info:
        load_task_file(path)
    assert time.process_time() - start < 1.0
    assert info.value.diagnostics and all(d.line >= 1 and d.col >= 1
                                          for d in info.value.diagnostics)


def test_generated_cases_are_generated_not_committed():
    assert not any((BAD_DIR / f"{name}.yaml").exists() for name in GENERATED)

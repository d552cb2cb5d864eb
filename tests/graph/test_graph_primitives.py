"""The primitive library: bundled files, lookups, and clear errors for bad files."""

from __future__ import annotations

from pathlib import Path

import pytest

from csgc.graph.primitives import (
    PrimitiveFileError,
    PrimitiveLibrary,
    UnknownPrimitiveError,
    load_primitive_file,
)

PAPER_STATES = {
    "push-pull": ("sep1", "dbl-f", "sep2"),
    "lift-up": ("sep1", "dbl-f1", "co", "dbl-f2", "sep2"),
    "tumble": ("sep1", "dbl-f1", "dbl-l", "dbl-f2", "sep2"),
    "pivot": ("sep1", "dbl-f1", "dbl-p1", "dbl-f2", "sep2"),
    "pivot-line": ("sep1", "dbl-f1", "dbl-l1", "dbl-l2", "dbl-f2", "sep2"),
}


@pytest.fixture(scope="module")
def library() -> PrimitiveLibrary:
    return PrimitiveLibrary.load()


def test_bundled_library_holds_the_paper_primitives(library):
    assert library.names() == sorted(PAPER_STATES)
    for name, states in PAPER_STATES.items():
        assert library.get(name).states == states
    assert library.allowed_arms() == {name: {"single", "dual"} for name in PAPER_STATES}


def test_pivot_variants_loop_back_to_their_first_tilt(library):
    (point_loop,) = library.get("pivot").loops
    assert (point_loop.source, point_loop.target, point_loop.outcome) == (
        "dbl-f2-manip", "dbl-f1->dbl-p1", "not-converged")
    (line_loop,) = library.get("pivot-line").loops
    assert (line_loop.source, line_loop.target) == ("dbl-f2-manip", "dbl-f1->dbl-l1")


def test_push_pull_detects_tumbling_and_joint_overload_for_a_switch(library):
    detectors = library.get("push-pull").detectors
    assert [(d.phase, d.outcome, d.recovery) for d in detectors] == [
        ("dbl-f-manip", "tumbling", "switch"), ("dbl-f-manip", "joint-overload", "switch")]


def test_release_phase_is_the_last_transition(library):
    assert library.get("push-pull").release_phase == "dbl-f->sep2"
    assert library.get("lift-up").release_phase == "dbl-f2->sep2"


def test_unknown_primitive_suggests_the_closest_name(library):
    with pytest.raises(KeyError) as info:
        library.get("push-pul")
    assert isinstance(info.value, UnknownPrimitiveError)
    assert str(info.value) == (
        "unknown primitive 'push-pul'; did you mean 'push-pull'? "
        "known: lift-up, pivot, pivot-line, push-pull, tumble")
    with pytest.raises(UnknownPrimitiveError, match="known: lift-up") as info:
        library.get("zzz")
    assert "did you mean" not in str(info.value)


def test_default_directory_follows_the_environment(tmp_path, monkeypatch):
    (tmp_path / "slide.yaml").write_text("name: slide\ndescription: d\nstates: [sep1, dbl-f, sep2]\n")
    monkeypatch.setenv("CSGC_PRIMITIVES_PATH", str(tmp_path))
    assert PrimitiveLibrary.load().names() == ["slide"]


GOOD = "name: {name}\ndescription: test\nstates: [sep1, dbl-f, sep2]\n"

BAD_FILES = {
    "unknown-field": (GOOD + "colour: red\n", "unknown field 'colour'; known: name, description"),
    "bad-state": ("name: bad-state\ndescription: d\nstates: [sep1, dbl-q, sep2]\n",
                  "states: invalid contact state 'dbl-q'; expected one of sep, dbl-f"),
    "no-sep1": ("name: no-sep1\ndescription: d\nstates: [dbl-f1, co, sep2]\n",
                "states: must start with 'sep1' (reaching)"),
    "too-short": ("name: too-short\ndescription: d\nstates: [sep1, sep2]\n", "states: needs at least sep1"),
    "sep-in-middle": ("name: sep-in-middle\ndescription: d\nstates: [sep1, dbl-f1, sep, dbl-f2, sep2]\n",
                      "state sep between sep1 and sep2 must have OR contact all-on"),
    "err-planned": ("name: err-planned\ndescription: d\nstates: [sep1, err, sep2]\n",
                    "'err' is detected, never planned"),
    "both-change": ("name: both-change\ndescription: d\nstates: [sep1, co, sep2]\n",
                    "transition sep1->co changes both the OR contact (all-off->all-on) "
                    "and the OE contact (face->none)"),
    "repeated": ("name: repeated\ndescription: d\nstates: [sep1, dbl-f1, dbl-l, dbl-f1, sep2]\n",
                 "states: labels must be unique, repeated: dbl-f1"),
    "no-arms": (GOOD + "arms: []\n", "arms: must list at least one of: single, dual"),
    "bad-arms": (GOOD + "arms: [triple]\n", "arms.0: Input should be 'single' or 'dual'"),
    "missing-description": ("name: missing-description\nstates: [sep1, dbl-f, sep2]\n",
                            "description: Field required"),
    "detector-phase": (GOOD + "detectors: [{phase: dbl-x-manip, outcome: slip}]\n",
                       "detectors.0.phase: 'dbl-x-manip' is not a phase of sep1-manip, sep1->dbl-f"),
    "detector-on-release": (GOOD + "detectors: [{phase: dbl-f->sep2, outcome: slip}]\n",
                            "detectors.0.phase: detectors sit on phases from 'sep1->dbl-f' up to, not including, the release phase 'dbl-f->sep2'"),
    "detector-reserved": (GOOD + "detectors: [{phase: dbl-f-manip, outcome: done}]\n",
                          "detectors.0.outcome: 'done' is reserved by the graph generator"),
    "detector-twice": (GOOD + "detectors: [{phase: dbl-f-manip, outcome: slip},"
                       " {phase: dbl-f-manip, outcome: slip}]\n", "detectors.1.outcome: 'slip' declared twice on 'dbl-f-manip'"),
    "detector-recovery": (GOOD + "detectors: [{phase: dbl-f-manip, outcome: slip, recovery: pray}]\n",
                          "detectors.0.recovery"),
    "loop-forward": (GOOD + "loops: [{from: sep1-manip, to: dbl-f-manip, outcome: again}]\n",
                     "loops.0: a loop returns to an earlier phase; 'dbl-f-manip' does not come before 'sep1-manip'"),
    "loop-bad-label": (GOOD + "loops: [{from: dbl-f-manip, to: sep1->dbl-f, outcome: Again}]\n",
                       "loops.0.outcome: 'Again' must be lowercase"),
    "loop-extra": (GOOD + "loops: [{from: dbl-f-manip, to: sep1->dbl-f, outcome: again, x: 1}]\n",
                   "unknown field 'x'; known: from, to, outcome"),
    "yaml-syntax": ("name: yaml-syntax\nstates: [sep1, dbl-f\n", "line 3, column 1: invalid YAML: expected ',' or ']'"),
    "duplicate-key": (GOOD + "name: again\n", "line 4, column 1: invalid YAML: duplicate key 'name'"),
    "not-mapping": ("- sep1\n- sep2\n", "expected a mapping with name, description, states; got list"),
    "empty": ("", "the file is empty"),
    "name-mismatch": (GOOD.replace("{name}", "other"), "name 'other' must match the file name"),
    "python-tag": (GOOD + "x: !!python/object/apply:os.system [true]\n",
                   "could not determine a constructor for the tag"),
}


@pytest.mark.parametrize("stem", sorted(BAD_FILES))
def test_bad_primitive_file_gives_a_clear_message(tmp_path, stem):
    text, expected = BAD_FILES[stem]
    path = tmp_path / f"{stem}.yaml"
    path.write_text(text.replace("{name}", stem))
    with pytest.raises(PrimitiveFileError) as info:
        load_primitive_file(path)
    message = str(info.value)
    assert message.startswith(f"{path}: error: ")
    assert expected in message
    assert info.value.path == path


def test_non_utf8_file(tmp_path):
    path = tmp_path / "binary.yaml"
    path.write_bytes(b"name: \xff\xfe\n")
    with pytest.raises(PrimitiveFileError, match=r"binary.yaml: error: not UTF-8 text \(byte 6\)"):
        load_primitive_file(path)


def test_library_names_the_bad_file_among_good_ones(tmp_path):
    (tmp_path / "good.yaml").write_text(GOOD.replace("{name}", "good"))
    (tmp_path / "typo.yaml").write_text(GOOD.replace("{name}", "typo") + "stats: []\n")
    with pytest.raises(PrimitiveFileError) as info:
        PrimitiveLibrary.load(tmp_path)
    assert info.value.path == tmp_path / "typo.yaml"
    assert "unknown field 'stats'" in str(info.value)


def test_missing_or_empty_library_folder(tmp_path):
    with pytest.raises(PrimitiveFileError, match="no primitive files"):
        PrimitiveLibrary.load(tmp_path)
    with pytest.raises(PrimitiveFileError, match="does not exist"):
        PrimitiveLibrary.load(tmp_path / "nowhere")


def test_directory_instead_of_file(tmp_path):
    folder = tmp_path / "folder.yaml"
    folder.mkdir()
    with pytest.raises(PrimitiveFileError, match="cannot read file"):
        load_primitive_file(folder)


def test_bundled_files_are_the_library_folder():
    from csgc.paths import primitives_dir

    assert sorted(p.stem for p in Path(primitives_dir()).glob("*.yaml")) == sorted(PAPER_STATES)

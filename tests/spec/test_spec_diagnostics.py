"""Diagnostic rendering and hints."""

from __future__ import annotations

from csgc.spec import Diagnostic, SpecError, did_you_mean, format_github, format_text, to_json
from csgc.spec.diagnostics import format_yaml_path

D = Diagnostic("error", "tasks/x.yaml", 12, 15, "tasks[1].primitives[0].type",
               "unknown primitive 'push-pul'",
               "did you mean 'push-pull'? known: lift-up, pivot, push-pull, tumble")


def test_text_rendering():
    assert format_text(D) == (
        "tasks/x.yaml:12:15: error: unknown primitive 'push-pul'\n"
        "  at: tasks[1].primitives[0].type\n"
        "  hint: did you mean 'push-pull'? known: lift-up, pivot, push-pull, tumble")
    bare = Diagnostic("warning", "f.yaml", 1, 1, "", "something")
    assert format_text(bare) == "f.yaml:1:1: warning: something"


def test_github_rendering_escapes_properties_and_data():
    text = format_github(D)
    assert text.startswith("::error file=tasks/x.yaml,line=12,col=15,title=csgc error::")
    assert "unknown primitive 'push-pul' (at tasks[1].primitives[0].type); hint: did you" in text
    odd = Diagnostic("warning", "a,b:c.yaml", 2, 3, "", "50% done\nnext")
    assert format_github(odd) == \
        "::warning file=a%2Cb%3Ac.yaml,line=2,col=3,title=csgc warning::50%25 done%0Anext"


def test_json_rendering_has_every_field():
    assert to_json(D) == {"level": "error", "file": "tasks/x.yaml", "line": 12, "col": 15,
                          "yaml_path": "tasks[1].primitives[0].type",
                          "message": "unknown primitive 'push-pul'", "hint": D.hint}


def test_did_you_mean():
    known = ["push-pull", "lift-up", "pivot", "tumble"]
    assert did_you_mean("push-pul", known) == \
        "did you mean 'push-pull'? known: lift-up, pivot, push-pull, tumble"
    assert did_you_mean("zzzzzz", known) == "known: lift-up, pivot, push-pull, tumble"
    assert did_you_mean("x", []) is None
    assert did_you_mean(3, ["a"]) == "known: a"


def test_yaml_path_format():
    assert format_yaml_path(("tasks", 1, "primitives", 0, "type")) == \
        "tasks[1].primitives[0].type"
    assert format_yaml_path(()) == ""
    assert format_yaml_path(("objects", "cart")) == "objects.cart"


def test_spec_error_sorts_and_deduplicates():
    late = Diagnostic("error", "f.yaml", 9, 1, "", "late")
    early = Diagnostic("error", "f.yaml", 2, 5, "", "early")
    err = SpecError([late, early, late])
    assert err.diagnostics == [early, late]
    assert "2 error(s)" in str(err) and "f.yaml:2:5: early" in str(err)

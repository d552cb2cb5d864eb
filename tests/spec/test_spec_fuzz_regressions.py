"""Crashes bench/fuzz_validate.py found, kept as tests; and a small run of the bench."""

from __future__ import annotations

import importlib.util
import sys
from pathlib import Path

import pytest

from csgc.spec import SpecError, load_task_file

ROOT = Path(__file__).resolve().parents[2]
CART = ROOT / "tasks" / "cart-push.yaml"


def _bench():
    spec = importlib.util.spec_from_file_location("fuzz_validate",
                                                  ROOT / "bench" / "fuzz_validate.py")
    module = importlib.util.module_from_spec(spec)
    sys.modules["fuzz_validate"] = module
    spec.loader.exec_module(module)
    return module


@pytest.mark.parametrize("override, message", [
    # seed 7, case 17932: 1/(control_hz * physics_dt_s) overflowed round() (OverflowError)
    ("run.control_hz=1.0e-320", "the control period 1/control_hz = inf s"),
    ("run.physics_dt_s=1.0e-320", "must be a whole multiple of physics_dt_s"),
    ("run.control_hz=1.0e+300", "less than or equal to 10000"),
])
def test_denormal_and_huge_rates_are_diagnostics(override, message):
    with pytest.raises(SpecError) as info:
        load_task_file(CART, [override])
    (d,) = [d for d in info.value.diagnostics if d.is_error]
    assert message in d.message and d.line >= 1 and d.col >= 1


def test_a_tag_pyyaml_cannot_construct_is_a_diagnostic(tmp_path):
    # seed 20261218, case 40: '!!timestamp x' raised AttributeError inside PyYAML
    f = tmp_path / "f.yaml"
    f.write_text(CART.read_text().replace("csgc: 1", "csgc: !!timestamp x", 1))
    with pytest.raises(SpecError) as info:
        load_task_file(f)
    (d,) = info.value.diagnostics
    assert d.message == "invalid !!timestamp value 'x'" and d.line >= 1 and d.hint


def test_the_fuzz_bench_runs_clean_on_a_small_sample(capsys):
    bench = _bench()
    assert bench.main(["--files", "400", "--seed", "3", "--cli", "10"]) == 0
    out = capsys.readouterr().out
    assert "all           400" in out and "files/s" in out and "OK: 0 failing files" in out


def test_the_bench_catches_a_crash_and_an_unlocated_error(tmp_path):
    """The bench's own checks can fail: a crash is exit 1, a diagnostic without a
    usable location is a problem."""
    bench = _bench()
    from csgc.spec.diagnostics import Diagnostic, SpecError as Err

    def crash(path, sets, ctx):
        raise KeyError("boom")

    def unlocated(path, sets, ctx):
        raise Err([Diagnostic("error", str(path), 0, 1, "", "no line")])

    def beyond(path, sets, ctx):
        raise Err([Diagnostic("error", str(path), 999, 1, "", "past the end")])

    case = bench.Case(0, "text", "csgc: 1\n")
    r = bench.check_case(case, tmp_path, None, crash, Err)
    assert r["code"] == 1 and "KeyError" in r["problems"][0]
    assert bench.check_case(case, tmp_path, None, unlocated, Err)["problems"]
    assert bench.check_case(case, tmp_path, None, beyond, Err)["problems"]

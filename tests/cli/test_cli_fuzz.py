"""Fuzz the whole validate pipeline (spec, graph, compiler) through the CLI.

Mutations of the bundled task files must give exit 0 (still valid) or 2 (diagnostics),
never an internal error (1) or a traceback. Seeded, so failures reproduce.
"""

from __future__ import annotations

import random
from pathlib import Path

from typer.testing import CliRunner

from csgc.cli import app

ROOT = Path(__file__).resolve().parents[2]
SOURCES = [p.read_text() for p in sorted((ROOT / "tasks").glob("*.yaml"))]
CASES = 800

TOKENS = ["push-pull", "pivot", "lift-up", "dual", "single", "left", "right", "-1", "1e9",
          "null", "[]", "{}", "&a", "*a", "!!python/object:os.system", "priority: 1",
          "phase: final", "hand: left", "kind: door", "\t", "'", '"', ":", "- ", "~"]


def _mutate(text: str, rng: random.Random) -> str:
    lines = text.splitlines()
    op = rng.randrange(7)
    i = rng.randrange(len(lines))
    if op == 0:
        del lines[i]
    elif op == 1:
        lines.insert(i, lines[rng.randrange(len(lines))])
    elif op == 2:
        j = rng.randrange(len(lines))
        lines[i], lines[j] = lines[j], lines[i]
    elif op == 3:
        line = lines[i]
        k = rng.randrange(len(line) + 1)
        lines[i] = line[:k] + rng.choice(TOKENS) + line[k:]
    elif op == 4:
        words = lines[i].split(" ")
        w = rng.randrange(len(words))
        words[w] = rng.choice(TOKENS)
        lines[i] = " ".join(words)
    elif op == 5:
        lines[i] = " " * rng.randrange(1, 4) + lines[i]
    else:
        return text[: rng.randrange(len(text))]
    return "\n".join(lines) + "\n"


def test_mutated_bundled_files_never_crash(tmp_path):
    rng = random.Random(20261212)
    runner = CliRunner()
    codes = {0: 0, 2: 0}
    for case in range(CASES):
        text = SOURCES[case % len(SOURCES)]
        for _ in range(rng.randrange(1, 4)):
            text = _mutate(text, rng)
        f = tmp_path / f"case{case}.yaml"
        f.write_text(text)
        result = runner.invoke(app, ["validate", str(f)])
        assert result.exit_code in (0, 2), (case, result.output, text)
        assert "Traceback" not in result.output, (case, text)
        if result.exit_code == 2:
            assert f"{f}:" in result.output, (case, result.output)
        codes[result.exit_code] += 1
    assert codes[2] > CASES // 2  # most mutations must be caught as errors

"""Fuzz the loader with mutated bundled files: it either loads or raises SpecError with
located diagnostics; no other exception ever escapes (fixed seed, deterministic)."""

from __future__ import annotations

import random
import time
from collections import Counter
from pathlib import Path

from csgc.spec import SpecError, check_references, load_task_bytes

ROOT = Path(__file__).resolve().parents[2]
SOURCES = [p.read_bytes() for p in sorted((ROOT / "tasks").glob("*.yaml"))]
CASES = 4000
SEED = 20260512
PRIMITIVES = {"push-pull": {"single", "dual"}, "lift-up": {"dual"}, "pivot": {"dual"},
              "tumble": {"single", "dual"}}
OVERRIDES = ["run.seed=3", "tasks.0.objective.speed_mps=0.2", "objects.cart.sim.mass_kg=x",
             "tasks.9.name=a", "nope=1", "tasks.0.primitives.0.arms=single", "faults=[]"]
TOKENS = [b"{", b"}", b"[", b"]", b":", b",", b"-", b"&a", b"*a", b"!!str", b"? ", b"'", b'"',
          b"#", b"|", b">", b"\t", b"%YAML 1.1", b"---", b"...", b"<<", b"null", b"1e400",
          b"~", b"\xff", b"\x00", b"\xc3", b"\r", "é".encode()]


def _lines(raw: bytes) -> list[bytes]:
    return raw.splitlines(keepends=True) or [b""]


def mutate(raw: bytes, rng: random.Random) -> bytes:
    """Apply 1-3 random edits of the kinds a person or a broken tool makes."""
    for _ in range(rng.randint(1, 3)):
        lines = _lines(raw)
        i = rng.randrange(len(lines))
        op = rng.randrange(9)
        if op == 0:  # delete a line
            del lines[i]
        elif op == 1:  # duplicate a line
            lines.insert(i, lines[i])
        elif op == 2:  # swap two lines
            j = rng.randrange(len(lines))
            lines[i], lines[j] = lines[j], lines[i]
        elif op == 3:  # change indentation
            delta = rng.choice([-4, -2, -1, 1, 2, 4])
            line = lines[i]
            lines[i] = line[min(-delta, len(line)):] if delta < 0 else b" " * delta + line
        elif op == 4 and raw:  # flip a character
            pos = rng.randrange(len(raw))
            raw = raw[:pos] + bytes([rng.randrange(256)]) + raw[pos + 1:]
            continue
        elif op == 5:  # truncate
            raw = raw[:rng.randrange(len(raw) + 1)]
            continue
        elif op == 6:  # insert random bytes
            pos = rng.randrange(len(raw) + 1)
            raw = raw[:pos] + bytes(rng.randrange(256) for _ in range(rng.randint(1, 8))) \
                + raw[pos:]
            continue
        elif op == 7:  # insert a YAML token
            pos = rng.randrange(len(raw) + 1)
            raw = raw[:pos] + rng.choice(TOKENS) + raw[pos:]
            continue
        else:  # replace a value after a colon
            line = lines[i]
            if b": " in line:
                head = line.split(b": ", 1)[0]
                lines[i] = head + b": " + rng.choice(
                    [b"0", b"-1", b"yes", b"[]", b"{}", b"x", b"1.5", b"[1, 2]", b"''"]) + b"\n"
        raw = b"".join(lines)
    return raw


def test_mutated_files_load_or_fail_cleanly():
    rng = random.Random(SEED)
    outcomes: Counter[str] = Counter()
    start = time.process_time()
    for case in range(CASES):
        raw = mutate(rng.choice(SOURCES), rng)
        overrides = rng.sample(OVERRIDES, rng.randint(0, 2)) if case % 5 == 0 else []
        try:
            loaded = load_task_bytes(raw, f"case{case}.yaml", overrides)
        except SpecError as exc:
            errors = [d for d in exc.diagnostics if d.is_error]
            assert errors, f"case {case}: SpecError without an error diagnostic"
            for d in exc.diagnostics:
                assert d.line >= 1 and d.col >= 1 and d.message, (case, d)
            outcomes["error"] += 1
        else:
            for d in check_references(loaded, PRIMITIVES, ["hrp2box"]):
                assert d.line >= 1 and d.col >= 1
            outcomes["loaded"] += 1
    elapsed = time.process_time() - start
    assert sum(outcomes.values()) == CASES
    # The mutations must exercise both paths, not only one.
    assert outcomes["error"] > CASES // 4 and outcomes["loaded"] > CASES // 20, outcomes
    assert elapsed < 20.0, f"{CASES} cases took {elapsed:.1f} s"

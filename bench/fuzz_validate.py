"""Fuzz the validation entry point at scale: every file exits 0 or 2, never crashes, and
every error carries a location.

    python bench/fuzz_validate.py                 # 12,000 files, seed 20261218
    python bench/fuzz_validate.py --files 50000 --seed 7 --keep /tmp/fuzz-failures

Files come from five families, drawn in turn from one seeded ``random.Random``:

* ``text``: line-level mutations of every bundled task file (drop, duplicate, swap,
  re-indent, truncate, insert tokens) and broken YAML (tabs, unbalanced brackets,
  control characters, NUL bytes, invalid UTF-8, BOMs, ``---``, merge keys, tags,
  undefined aliases, deep nesting, long lines);
* ``data``: structural mutations of the bundled files' parsed data, dumped back as YAML:
  drop, rename (typos), duplicate and add keys, retype values (number <-> string <-> bool
  <-> list <-> mapping <-> null), out-of-range numbers (negative, zero, 1e308, nan, inf,
  2**63), unknown kinds, arms, hands, primitives and objective types, empty collections,
  moved objects (onto the robot, each other, through walls) and random rooms;
* ``override``: the bundled files with random ``--set PATH=VALUE`` expressions (real and
  made-up paths, any YAML value, malformed expressions);
* ``generated``: random task files from a grammar close to the schema: 60 % valid in
  form with objects of every kind anywhere in random rooms (so that the placement,
  reference, graph and compiler checks decide), 40 % with random slips everywhere
  (kinds, names, arms, hands, priorities, objectives, faults, run settings);
* ``noise``: random YAML documents and random bytes.

Each file is written to a scratch folder and checked in-process with the entry point
``csgc validate`` uses (``csgc.compiler.compile_file`` with one
``CompileContext.default()``): returning is exit 0, a ``SpecError`` with at least one
error is exit 2, anything else is a crash (the CLI's exit 1). Every diagnostic must have
a file (the case, or ``<--set ...>`` for an override), a line within the file (1 to its
line count + 1), a column >= 1 and a message. ``--cli N`` also runs N of the cases
through the real CLI (typer's runner) and checks its exit code and ``FILE:LINE:COL:``
output. Prints counts per family and the rate (files/s); exits 1 on any failure.
"""

from __future__ import annotations

import argparse
import copy
import math
import random
import sys
import tempfile
import time
import traceback
from collections import Counter
from pathlib import Path
from typing import Any

import yaml

ROOT = Path(__file__).resolve().parents[1]
TASK_FILES = sorted((ROOT / "tasks").glob("*.yaml"))
FAMILIES = ("text", "data", "override", "generated", "noise")

KINDS = ["cart", "basket", "shelf", "door"]
PRIMITIVE_TYPES = ["push-pull", "lift-up", "pivot"]
JUNK_WORDS = ["table", "fly", "triple", "middle", "push-pul", "Cart", "", "kind", "none",
              "pivot ", "lift_up", "dbl-f", "final", "start", "sep1->dbl-f", "0", "yes"]
NUMBERS = [-1, 0, -0.0, 1e308, -1e308, 1e-320, 10**30, 2**63, -(2**63) - 1, float("nan"),
           float("inf"), float("-inf"), 0.5, 1e9, 181, -181, 361, 3, 0.001, 100000]
TOKENS = ["push-pull", "pivot", "lift-up", "dual", "single", "left", "right", "-1", "1e9",
          "null", "[]", "{}", "&a", "*a", "*zz", "!!python/object:os.system", "!!binary",
          "!custom", "priority: 1", "phase: final", "hand: left", "kind: door", "<<: *a",
          "\t", "'", '"', ":", "- ", "~", "? ", "|", ">", "%YAML 1.1", "---", "...", "#",
          "{", "}", "[", "]", ",", "&", "*", "@", "`", "\u00e9", "\U0001f600"]
FAULT_KINDS = ["early-grasp", "grasp-slip", "obstacle", "mass-change", "sensor-noise",
               "sensor-dropout"]


# --------------------------------------------------------------------------- text
def mutate_text(text: str, rng: random.Random) -> str | bytes:
    """One line-level mutation or one piece of broken YAML."""
    lines = text.splitlines() or [""]
    i = rng.randrange(len(lines))
    op = rng.randrange(16)
    if op == 0:
        del lines[i]
    elif op == 1:
        lines.insert(i, lines[rng.randrange(len(lines))])  # a duplicated key, often
    elif op == 2:
        j = rng.randrange(len(lines))
        lines[i], lines[j] = lines[j], lines[i]
    elif op == 3:
        k = rng.randrange(len(lines[i]) + 1)
        lines[i] = lines[i][:k] + rng.choice(TOKENS) + lines[i][k:]
    elif op == 4:
        words = lines[i].split(" ")
        words[rng.randrange(len(words))] = rng.choice(TOKENS)
        lines[i] = " ".join(words)
    elif op == 5:
        lines[i] = " " * rng.randrange(1, 5) + lines[i]
    elif op == 6:
        return text[: rng.randrange(len(text) + 1)]
    elif op == 7:
        lines[i] = "\t" + lines[i]
    elif op == 8:
        lines[i] = lines[i] + rng.choice(["[", "{", "]", "}", "'", '"', ": x: y"])
    elif op == 9:
        raw = text.encode()
        k = rng.randrange(len(raw) + 1)
        return raw[:k] + rng.choice([b"\x00", b"\xff\xfe", b"\xc3", b"\x80", b"\x07",
                                     b"\x1b[31m"]) + raw[k:]
    elif op == 10:
        return rng.choice(["\ufeff", "---\n", "%YAML 1.1\n---\n"]) + text + rng.choice(
            ["", "---\nx: 1\n", "...\n", "\n" * 50])
    elif op == 11:
        lines.insert(i, "anchor_here: &a {x: 1}")
        lines.insert(i + 1, rng.choice(["<<: *a", "y: *a", "z: *undefined", "*a: 1"]))
    elif op == 12:
        depth = rng.choice([10, 70, 2000])
        lines.insert(i, "deep: " + "[" * depth + "]" * depth)
    elif op == 13:
        lines[i] = lines[i] + " " + "x" * rng.choice([200, 10_000, 300_000])
    elif op == 14:
        k = rng.randrange(len(lines[i]) + 1)
        lines[i] = lines[i][:k] + rng.choice(["!!python/name:os.system", "!!set", "!!omap",
                                               "!!float", "!!int", "!!timestamp"]) + " " + \
            lines[i][k:]
    else:
        lines = lines[: i] + lines[i:][::-1]
    return "\n".join(lines) + "\n"


# --------------------------------------------------------------------------- data
def _paths(data: Any, prefix: tuple = ()) -> list[tuple]:
    out = [prefix]
    if isinstance(data, dict):
        for k, v in data.items():
            out.extend(_paths(v, prefix + (k,)))
    elif isinstance(data, list):
        for k, v in enumerate(data):
            out.extend(_paths(v, prefix + (k,)))
    return out


def _get(data: Any, path: tuple) -> Any:
    for p in path:
        data = data[p]
    return data


def _typo(word: str, rng: random.Random) -> str:
    if not word:
        return "x"
    k = rng.randrange(len(word))
    return rng.choice([word[:k] + word[k + 1:], word[:k] + word[k] * 2 + word[k + 1:],
                       word.upper(), word.replace("_", "-"), word + "s"])


def random_value(rng: random.Random, depth: int = 0) -> Any:
    r = rng.randrange(11 if depth < 3 else 7)
    if r == 0:
        return rng.choice(NUMBERS)
    if r == 1:
        return rng.uniform(-10, 10)
    if r == 2:
        return rng.choice(JUNK_WORDS + KINDS + PRIMITIVE_TYPES)
    if r == 3:
        return rng.choice([True, False, None])
    if r == 4:
        return rng.randrange(-5, 200)
    if r == 5:
        return "".join(rng.choice("abc-_ :é/\\{}[]") for _ in range(rng.randrange(0, 12)))
    if r == 6:
        return [rng.uniform(-3, 8) for _ in range(rng.choice([0, 1, 2, 3, 3, 3, 4]))]
    if r in (7, 8):
        return [random_value(rng, depth + 1) for _ in range(rng.randrange(0, 4))]
    return {rng.choice(["xyz", "kind", "pose", "type", "arms", "hand", "name", "object", "x",
                        "sim", "mass_kg", "yaw_deg", "objective", str(rng.randrange(9))]):
            random_value(rng, depth + 1) for _ in range(rng.randrange(0, 4))}


def _random_pose(rng: random.Random) -> dict:
    z = rng.choice([0.0, 0.0, 0.0, 0.75, 0.8, rng.uniform(-0.2, 2.0)])
    return {"xyz": [round(rng.uniform(-1.5, 7.5), 3), round(rng.uniform(-3.5, 3.5), 3), z],
            "yaw_deg": rng.choice([0, 90, -90, 180, rng.uniform(-360, 360)])}


def mutate_data(data: Any, rng: random.Random) -> Any:
    """One structural mutation of parsed task-file data (in place; returns the data)."""
    paths = _paths(data)
    path = rng.choice(paths[1:]) if len(paths) > 1 else ()
    parent = _get(data, path[:-1]) if path else None
    key = path[-1] if path else None
    op = rng.randrange(12)
    if path and op == 0:  # drop
        del parent[key]
    elif path and op == 1 and isinstance(parent, dict):  # rename (typo)
        parent[_typo(str(key), rng)] = parent.pop(key)
    elif path and op == 2:  # retype
        value = parent[key]
        parent[key] = rng.choice([str(value), [value], {"v": value}, None, True, 0,
                                  random_value(rng)])
    elif path and op == 3:  # out-of-range number
        parent[key] = rng.choice(NUMBERS)
    elif path and op == 4:  # an unknown word
        parent[key] = rng.choice(JUNK_WORDS)
    elif op == 5 and isinstance(_get(data, path), (dict, list)):  # add an unknown entry
        target = _get(data, path)
        if isinstance(target, dict):
            target[rng.choice(["extra", "kind", "hand", "priority", "sim", "pose",
                               _typo("objective", rng)])] = random_value(rng)
        else:
            target.append(copy.deepcopy(rng.choice(target)) if target and rng.random() < 0.6
                          else random_value(rng))
    elif path and op == 6:  # empty collection
        parent[key] = rng.choice([[], {}, "", None])
    elif op == 7 and isinstance(data.get("objects"), dict) and data["objects"]:  # move
        name = rng.choice(list(data["objects"]))
        if isinstance(data["objects"][name], dict):
            data["objects"][name]["pose"] = _random_pose(rng)
    elif op == 8:  # a random room
        data["room"] = rng.choice([
            None, {"min_xy_m": [rng.uniform(-2, 0.5), rng.uniform(-4, 0.5)],
                   "max_xy_m": [rng.uniform(0, 8), rng.uniform(-0.5, 4)],
                   "wall_height_m": rng.choice([0, 2.5, -1])}, random_value(rng)])
    elif path and op == 9 and isinstance(parent, list) and len(parent) > 1:  # swap
        j = rng.randrange(len(parent))
        parent[key], parent[j] = parent[j], parent[key]
    elif path and op == 10:  # a subtree from elsewhere
        parent[key] = copy.deepcopy(_get(data, rng.choice(paths)))
    else:  # kind / type / arms / hand swapped for another valid or junk one
        for p in paths:
            if p and p[-1] in ("kind", "type", "arms", "hand") and rng.random() < 0.3:
                try:  # an earlier swap may have replaced a container on the way
                    _get(data, p[:-1])[p[-1]] = rng.choice(
                        KINDS + PRIMITIVE_TYPES + ["single", "dual", "left", "right"]
                        + JUNK_WORDS)
                except (TypeError, KeyError, IndexError):
                    continue
    return data


def dump(data: Any, rng: random.Random) -> str:
    return yaml.safe_dump(data, sort_keys=False, allow_unicode=True,
                          default_flow_style=rng.choice([False, None]), width=rng.choice(
                              [80, 1000]))


# --------------------------------------------------------------------------- generated
def _random_object(rng: random.Random) -> dict:
    kind = rng.choice(KINDS + (["crate"] if rng.random() < 0.05 else []))
    obj: dict[str, Any] = {"kind": kind, "pose": _random_pose(rng)}
    if kind == "cart":
        if rng.random() < 0.5:
            obj["size_m"] = [round(rng.uniform(0.2, 1.5), 2), round(rng.uniform(0.2, 1.0), 2),
                             round(rng.uniform(0.3, 1.2), 2)]
        if rng.random() < 0.5:
            obj["deck_height_m"] = rng.choice([0.75, 0.8, rng.uniform(-0.1, 1.5)])
        if rng.random() < 0.3:
            obj["handle_height_m"] = rng.uniform(0.3, 1.4)
        obj["sim"] = {"mass_kg": rng.uniform(-1, 40), "resistance_force_n": rng.uniform(0, 40)}
    elif kind == "basket":
        obj["size_m"] = [rng.uniform(0.1, 0.6), rng.uniform(0.1, 0.6), rng.uniform(0.1, 0.5)]
        obj["handles"] = {"spacing_m": rng.uniform(0.1, 0.8), "height_m": rng.uniform(0, 0.5)}
        obj["sim"] = {"mass_kg": rng.uniform(0.1, 20), "com_m": [0.0, 0.0, rng.uniform(0, .3)]}
    elif kind == "shelf":
        obj["size_m"] = [rng.uniform(0.2, 0.8), rng.uniform(0.3, 1.5), rng.uniform(0.5, 2.5)]
        obj["grasp_height_m"] = rng.uniform(0.3, 1.6)
    elif kind == "door":
        obj["width_m"] = rng.uniform(0.4, 1.4)
        obj["hinge_side"] = rng.choice(["left", "right", "middle"])
        obj["opens"] = rng.choice(["push", "pull"])
        obj["knob_height_m"] = rng.uniform(0.3, 1.5)
        if rng.random() < 0.3:
            obj["max_open_deg"] = rng.uniform(-10, 200)
    if rng.random() < 0.05:
        obj[rng.choice(["colour", "mass_kg", "sim"])] = random_value(rng)
    return obj


def _random_task(rng: random.Random, names: list[str], i: int) -> dict:
    obj = rng.choice(names + ["ghost"]) if names else "ghost"
    prims = []
    for _ in range(rng.choice([0, 1, 1, 1, 2, 3])):
        p: dict[str, Any] = {"type": rng.choice(PRIMITIVE_TYPES + ["walk"]),
                             "arms": rng.choice(["dual", "dual", "single", "triple"])}
        if p["arms"] == "single" or rng.random() < 0.1:
            p["hand"] = rng.choice(["left", "right", "both"])
        if rng.random() < 0.3:
            p["priority"] = rng.randrange(0, 4)
        prims.append(p)
    objective = rng.choice([
        {"move_by": {"xyz": [rng.uniform(-2, 2), rng.uniform(-2, 2), 0.0]}},
        {"pose": _random_pose(rng)},
        {"hinge_deg": rng.uniform(-200, 200)},
        {"place_on": {"object": rng.choice(names + ["ghost"]) if names else "ghost"}},
        {"velocity": {"vx_mps": rng.uniform(-0.3, 0.3), rng.choice(
            ["distance_m", "after_s"]): rng.uniform(-1, 10)}},
        {"move_by": {"xyz": [1, 0, 0]}, "hinge_deg": 10},
        {},
    ])
    if rng.random() < 0.3:
        objective["time_limit_s"] = rng.uniform(-5, 300)
    return {"name": rng.choice([f"task-{i}", f"task-{i}", "dup", "bad name!"]),
            "object": obj, "primitives": prims, "objective": objective}


def _clean_task(rng: random.Random, names: list[str], kinds: dict, i: int) -> dict:
    """A task valid in form for one of ``names`` (what a careful user would write)."""
    obj = rng.choice(names)
    kind = kinds[obj]
    if kind == "door":
        return {"name": f"task-{i}", "object": obj,
                "primitives": [{"type": "push-pull", "arms": "single",
                                "hand": rng.choice(["left", "right"])}],
                "objective": {"hinge_deg": round(rng.uniform(10, 90), 1)}}
    supports = [n for n in names if n != obj and kinds[n] != "door"]
    if kind == "basket" and supports and rng.random() < 0.5:
        return {"name": f"task-{i}", "object": obj,
                "primitives": [{"type": "lift-up", "arms": "dual"}],
                "objective": {"place_on": {"object": rng.choice(supports)}}}
    prims = [{"type": "push-pull", "arms": "dual"}]
    if kind == "shelf" and rng.random() < 0.5:
        prims = [{"type": "push-pull", "arms": "dual", "priority": 1},
                 {"type": "pivot", "arms": "dual", "priority": 2}]
    objective = rng.choice([{"move_by": {"xyz": [round(rng.uniform(-1, 2), 2), 0.0, 0.0]}},
                            {"pose": _random_pose(rng)}])
    objective["pose" if "pose" in objective else "move_by"]["xyz"][2] = 0.0
    return {"name": f"task-{i}", "object": obj, "primitives": prims, "objective": objective}


def generate_clean_document(rng: random.Random) -> dict:
    """A task file valid in form with objects anywhere: the placement, reference, graph
    and compiler checks decide."""
    doc: dict[str, Any] = {"csgc": 1, "robot": "hrp2box"}
    if rng.random() < 0.6:
        doc["room"] = {"min_xy_m": [round(rng.uniform(-2.0, 0.0), 2),
                                    round(rng.uniform(-4.0, -0.5), 2)],
                       "max_xy_m": [round(rng.uniform(1.0, 8.0), 2),
                                    round(rng.uniform(0.5, 4.0), 2)],
                       "wall_height_m": 2.5}
    kinds = {}
    objects = {}
    for k in range(rng.randrange(1, 6)):
        kind = rng.choice(KINDS)
        name = f"{kind}{k}"
        obj = _random_object(rng)
        while obj["kind"] != kind or obj.get("hinge_side") == "middle":
            obj = _random_object(rng)
        for key in ("colour", "mass_kg"):
            obj.pop(key, None)
        obj["sim"] = {}
        obj.pop("max_open_deg", None)
        if kind == "cart":
            obj.pop("deck_height_m", None)
            obj.pop("handle_height_m", None)
        if kind == "basket":
            obj["handles"]["spacing_m"] = obj["size_m"][1] + rng.uniform(0.05, 0.2)
            obj["handles"]["height_m"] = rng.uniform(0.1, obj["size_m"][2] + 0.05)
        if rng.random() < 0.5:
            obj["pose"]["xyz"][2] = 0.0
        kinds[name], objects[name] = kind, obj
    doc["objects"] = objects
    names = list(objects)
    doc["tasks"] = [_clean_task(rng, names, kinds, i) for i in range(rng.randrange(1, 4))]
    return doc


def generate_document(rng: random.Random) -> dict:
    doc: dict[str, Any] = {"csgc": rng.choice([1, 1, 1, 1, 2, "1"]),
                           "robot": rng.choice(["hrp2box"] * 8 + ["hrp2", "atlas"])}
    if rng.random() < 0.6:
        x0, y0 = rng.uniform(-2.0, 0.2), rng.uniform(-4.0, -0.2)
        doc["room"] = {"min_xy_m": [x0, y0], "max_xy_m": [rng.uniform(1.0, 8.0),
                                                          rng.uniform(0.2, 4.0)],
                       "wall_height_m": rng.choice([2.5, 2.5, 0.0])}
    names = [f"{rng.choice(KINDS)}{k}" for k in range(rng.randrange(0, 6))]
    doc["objects"] = {n: _random_object(rng) for n in names}
    doc["tasks"] = [_random_task(rng, names, i) for i in range(rng.randrange(0, 5))]
    if rng.random() < 0.3 and doc["tasks"]:
        doc["faults"] = [{"task": rng.choice(doc["tasks"])["name"],
                          "phase": rng.choice(["sep1->dbl-f", "dbl-f-manip", "final", "x"]),
                          "kind": rng.choice(FAULT_KINDS + ["meteor"])}
                         for _ in range(rng.randrange(1, 3))]
    if rng.random() < 0.2:
        doc["run"] = {"control_hz": rng.choice([500, 333, 0, -1]),
                      "physics_dt_s": rng.choice([0.002, 0.003, 0.0])}
    return doc


def random_noise(rng: random.Random) -> str | bytes:
    if rng.random() < 0.3:
        return bytes(rng.randrange(256) for _ in range(rng.randrange(0, 300)))
    value = random_value(rng)
    if rng.random() < 0.7:
        value = {str(rng.choice(["csgc", "robot", "objects", "tasks", "x"])): random_value(rng)
                 for _ in range(rng.randrange(0, 6))}
    return yaml.safe_dump(value, default_flow_style=rng.choice([False, True]))


OVERRIDE_PATHS = ["csgc", "robot", "room", "room.min_xy_m", "room.max_xy_m.0",
                  "objects.cart.pose.xyz", "objects.cart.pose.xyz.2", "objects.cart.kind",
                  "objects.cart.sim.mass_kg", "objects.door.width_m", "objects.basket.pose",
                  "objects.shelf.size_m", "objects.nothing.pose", "tasks.0", "tasks.0.name",
                  "tasks.0.primitives.0.arms", "tasks.0.objective", "tasks.9.object",
                  "tasks.-1.name", "faults.0.phase", "run.seed", "run.control_hz", "", ".",
                  "tasks..name", "objects.cart.pose.xyz.7"]


def random_override(rng: random.Random) -> str:
    path = rng.choice(OVERRIDE_PATHS)
    value = yaml.safe_dump(random_value(rng), default_flow_style=True).strip()
    if value.endswith("..."):
        value = value[:-3].strip()
    form = rng.randrange(10)
    if form == 0:
        return path  # no '='
    if form == 1:
        return path + "=" + rng.choice(["[1,", "{", "*a", "!!python/object:x", "\t"])
    if form == 2:
        return f"{path}=[{rng.uniform(-1, 8):.2f}, {rng.uniform(-3, 3):.2f}, 0.0]"
    return f"{path}={value}"


# --------------------------------------------------------------------------- running
class Case:
    """One fuzz case: its family, content (text or bytes) and ``--set`` overrides."""

    __slots__ = ("index", "family", "content", "sets")

    def __init__(self, index: int, family: str, content: str | bytes, sets: tuple = ()):
        self.index, self.family, self.content, self.sets = index, family, content, sets


def make_cases(n: int, seed: int) -> list[Case]:
    """``n`` cases, the five families in turn, every bundled file in turn."""
    rng = random.Random(seed)
    texts = [p.read_text(encoding="utf-8") for p in TASK_FILES]
    datas = [yaml.safe_load(t) for t in texts]
    cases = []
    for i in range(n):
        family = FAMILIES[i % len(FAMILIES)]
        src = (i // len(FAMILIES)) % len(texts)
        sets: tuple = ()
        if family == "text":
            content: str | bytes = texts[src]
            for _ in range(rng.randrange(1, 4)):
                content = mutate_text(content if isinstance(content, str)
                                      else content.decode("utf-8", "replace"), rng)
        elif family == "data":
            data = copy.deepcopy(datas[src])
            for _ in range(rng.randrange(1, 4)):
                data = mutate_data(data, rng)
            content = dump(data, rng)
        elif family == "override":
            content = texts[src]
            sets = tuple(random_override(rng) for _ in range(rng.randrange(1, 4)))
        elif family == "generated":
            doc = generate_clean_document(rng) if rng.random() < 0.6 else \
                generate_document(rng)
            content = dump(doc, rng)
        else:
            content = random_noise(rng)
        cases.append(Case(i, family, content, sets))
    return cases


def location_problems(diags, path: str, n_lines: int) -> list[str]:
    """What is wrong with the diagnostics' locations (empty: all located)."""
    problems = []
    for d in diags:
        if d.file != path and not d.file.startswith("<--set"):
            problems.append(f"file {d.file!r} is neither the case nor a --set")
        if not (isinstance(d.line, int) and isinstance(d.col, int)) or d.line < 1 or d.col < 1:
            problems.append(f"no line/col: {d.line}:{d.col}")
        elif d.file == path and d.line > n_lines + 1:
            problems.append(f"line {d.line} beyond the file's {n_lines} lines")
        if not d.message:
            problems.append("empty message")
    return problems


def check_case(case: Case, folder: Path, ctx, compile_file, SpecError) -> dict:
    """Write the case, validate it in-process; a dict with ``code`` (0, 2, or 1 = crash),
    ``diags``, ``hints`` and ``problems`` (non-empty = the case failed)."""
    path = folder / f"case{case.index:06d}.yaml"
    raw = case.content.encode("utf-8", "surrogatepass") if isinstance(case.content, str) \
        else case.content
    path.write_bytes(raw)
    n_lines = raw.count(b"\n") + 1
    out = {"code": 0, "diags": 0, "hints": 0, "problems": [], "path": path}
    try:
        compile_file(path, case.sets, ctx)
    except SpecError as exc:
        errors = [d for d in exc.diagnostics if d.is_error]
        out.update(code=2, diags=len(exc.diagnostics), hints=sum(1 for d in errors if d.hint))
        if not errors:
            out["problems"].append("SpecError without an error diagnostic")
        out["problems"].extend(location_problems(exc.diagnostics, str(path), n_lines))
    except Exception:  # noqa: BLE001 - a crash is what we are looking for
        out.update(code=1)
        out["problems"].append("crash:\n" + traceback.format_exc())
    return out


def run_cli_sample(cases: list[Case], folder: Path, rng: random.Random, k: int) -> list[str]:
    """Run ``k`` cases through ``csgc validate`` itself; problems found."""
    from typer.testing import CliRunner

    from csgc.cli import app

    runner, problems = CliRunner(), []
    for case in rng.sample(cases, min(k, len(cases))):
        path = folder / f"case{case.index:06d}.yaml"
        args = ["validate", str(path)] + [a for s in case.sets for a in ("--set", s)]
        result = runner.invoke(app, args)
        text = result.output
        if result.exit_code not in (0, 2) or "Traceback" in text:
            problems.append(f"case {case.index}: CLI exit {result.exit_code}\n{text[-2000:]}")
        elif result.exit_code == 2 and f"{path}:" not in text and "<--set" not in text:
            problems.append(f"case {case.index}: no FILE:LINE:COL in the CLI output")
    return problems


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--files", type=int, default=12_000, help="number of cases (12000)")
    ap.add_argument("--seed", type=int, default=20261218)
    ap.add_argument("--cli", type=int, default=200,
                    help="also run this many cases through the CLI itself (200)")
    ap.add_argument("--keep", type=Path, default=None,
                    help="copy failing cases (and their --set) into this folder")
    args = ap.parse_args(argv)

    from csgc.compiler import CompileContext, compile_file
    from csgc.spec.diagnostics import SpecError

    ctx = CompileContext.default()
    t0 = time.perf_counter()
    cases = make_cases(args.files, args.seed)
    t_gen = time.perf_counter() - t0
    codes: dict[str, Counter] = {f: Counter() for f in FAMILIES}
    n_diags = n_hints = n_errors_files = 0
    failures = []
    with tempfile.TemporaryDirectory(prefix="csgc-fuzz-") as scratch:
        folder = Path(scratch)
        t1 = time.perf_counter()
        for case in cases:
            r = check_case(case, folder, ctx, compile_file, SpecError)
            codes[case.family][r["code"]] += 1
            n_diags += r["diags"]
            n_hints += r["hints"]
            n_errors_files += r["code"] == 2
            if r["problems"]:
                failures.append((case, r))
        t_check = time.perf_counter() - t1
        cli_problems = run_cli_sample(cases, folder, random.Random(args.seed + 1), args.cli) \
            if args.cli else []
        if args.keep and failures:
            args.keep.mkdir(parents=True, exist_ok=True)
            for case, r in failures:
                target = args.keep / r["path"].name
                target.write_bytes(r["path"].read_bytes())
                (target.with_suffix(".txt")).write_text(
                    f"sets: {list(case.sets)}\n" + "\n".join(r["problems"]) + "\n")

    print(f"fuzz_validate: {len(cases)} files, seed {args.seed}")
    print(f"{'family':<10} {'files':>6} {'exit 0':>7} {'exit 2':>7} {'crash':>6}")
    for f in FAMILIES:
        c = codes[f]
        print(f"{f:<10} {sum(c.values()):>6} {c[0]:>7} {c[2]:>7} {c[1]:>6}")
    total = Counter()
    for c in codes.values():
        total.update(c)
    print(f"{'all':<10} {len(cases):>6} {total[0]:>7} {total[2]:>7} {total[1]:>6}")
    print(f"diagnostics: {n_diags} in {n_errors_files} rejected files, every one located "
          f"unless listed below; errors with a hint: {n_hints}")
    rate = len(cases) / t_check if t_check > 0 else math.inf
    print(f"time: generate {t_gen:.1f} s, validate {t_check:.1f} s = {rate:.0f} files/s "
          f"(in-process, one CompileContext); CLI sample: {args.cli} cases")
    for case, r in failures[:10]:
        print(f"\nFAILED case {case.index} ({case.family}, sets {list(case.sets)}):")
        print("\n".join(r["problems"])[:3000])
    for p in cli_problems[:10]:
        print("\nFAILED " + p)
    bad = len(failures) + len(cli_problems)
    print(f"\n{'OK' if not bad else 'FAIL'}: {len(failures)} failing files, "
          f"{len(cli_problems)} CLI problems")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())

"""The bad-file corpus: how each case is loaded and how its diagnostics are rendered.

Shared by tests/spec/test_spec_bad_corpus.py and tests/spec/regen_snapshots.py. Each case in
bad/<name>.yaml has its expected rendering in bad/<name>.expected.txt; hostile cases that
cannot sensibly be committed (a file over the size cap, a directory, a missing path) are
generated into a temporary folder, with their snapshots beside the others.
"""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path

from csgc.spec import SpecError, check_references, format_text, load_task_file
from csgc.spec.diagnostics import sort_diagnostics
from csgc.spec.yaml_source import MAX_FILE_BYTES

BAD_DIR = Path(__file__).resolve().parent / "bad"

# A fixed stand-in for the primitive library and robots/ (the graph layer owns the real
# ones); reference checks in the corpus run against these.
KNOWN_PRIMITIVES = {
    "push-pull": {"single", "dual"},
    "lift-up": {"dual"},
    "tumble": {"single", "dual"},
    "pivot": {"dual"},
}
KNOWN_ROBOTS = ("hrp2box",)


def _huge_file(folder: Path) -> Path:
    path = folder / "huge-file.yaml"
    line = "# " + "x" * 77 + "\n"
    path.write_text("csgc: 1\n" + line * (MAX_FILE_BYTES // len(line) + 10), encoding="utf-8")
    return path


def _directory(folder: Path) -> Path:
    path = folder / "directory.yaml"
    path.mkdir()
    return path


def _missing_file(folder: Path) -> Path:
    return folder / "missing-file.yaml"


GENERATED: dict[str, Callable[[Path], Path]] = {
    "huge-file": _huge_file,
    "directory": _directory,
    "missing-file": _missing_file,
}


def committed_cases() -> list[str]:
    """Names of the committed corpus files (bad/<name>.yaml)."""
    return sorted(p.stem for p in BAD_DIR.glob("*.yaml"))


def all_cases() -> list[str]:
    return committed_cases() + sorted(GENERATED)


def case_path(name: str, scratch: Path) -> Path:
    """Path of case ``name``: the committed file, or one generated into ``scratch``."""
    if name in GENERATED:
        return GENERATED[name](scratch)
    return BAD_DIR / f"{name}.yaml"


def render(path: Path, name: str) -> str:
    """Load ``path`` (named ``<name>.yaml`` in diagnostics), run the reference checks if it
    validates, and render every diagnostic as text."""
    try:
        loaded = load_task_file(path, display_name=f"{name}.yaml")
    except SpecError as exc:
        diagnostics = exc.diagnostics
    else:
        diagnostics = sort_diagnostics(
            [*check_references(loaded, KNOWN_PRIMITIVES, KNOWN_ROBOTS), *loaded.warnings])
    if not diagnostics:
        return "(no diagnostics)\n"
    return "\n".join(format_text(d) for d in diagnostics) + "\n"


def expected_path(name: str) -> Path:
    return BAD_DIR / f"{name}.expected.txt"

"""Rewrite the golden graphs in tests/graph/golden/ from the current code.

Usage (from the repository root): ``python tests/graph/regen_golden.py``.
Review the diff (``git diff tests/graph/golden``) before committing it.
"""

from __future__ import annotations

import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

from graph_golden_cases import CASES, EXTENSIONS, GOLDEN_DIR, golden_path, render_case  # noqa: E402

from csgc.graph.primitives import PrimitiveLibrary  # noqa: E402


def main() -> int:
    library = PrimitiveLibrary.load()
    GOLDEN_DIR.mkdir(parents=True, exist_ok=True)
    written = 0
    for case in CASES:
        texts = render_case(case, library)
        for extension in EXTENSIONS:
            path = golden_path(case, extension)
            old = path.read_bytes() if path.exists() else None
            new = texts[extension].encode("utf-8")
            if old != new:
                path.write_bytes(new)
                written += 1
                print(f"wrote {path}")
    print(f"{written} golden file(s) changed, {len(CASES) * len(EXTENSIONS)} checked")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())

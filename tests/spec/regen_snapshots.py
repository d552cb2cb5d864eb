"""Rewrite the expected renderings of the bad-file corpus (tests/spec/bad/*.expected.txt).

Run from the repository root: ``python tests/spec/regen_snapshots.py``. Read the diff
before committing: every change is a change of what users see.
"""

from __future__ import annotations

import sys
import tempfile
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

from spec_bad_corpus import all_cases, case_path, expected_path, render  # noqa: E402


def main() -> None:
    with tempfile.TemporaryDirectory() as scratch:
        for name in all_cases():
            text = render(case_path(name, Path(scratch)), name)
            target = expected_path(name)
            old = target.read_text(encoding="utf-8") if target.exists() else None
            if old != text:
                target.write_text(text, encoding="utf-8")
                print(f"updated {target.name}")
    print(f"{len(all_cases())} cases")


if __name__ == "__main__":
    main()

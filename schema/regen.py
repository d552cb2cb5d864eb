"""Rewrite schema/csgc-task.schema.json from the task-file models.

Run from anywhere: ``python schema/regen.py``. A test (tests/spec/test_schema.py) fails
when the committed file differs from what the models generate.
"""

from pathlib import Path

from csgc.spec.schema import task_file_json_schema_text

TARGET = Path(__file__).resolve().parent / "csgc-task.schema.json"

if __name__ == "__main__":
    TARGET.write_text(task_file_json_schema_text(), encoding="utf-8")
    print(f"wrote {TARGET}")

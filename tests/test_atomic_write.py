import os

from csgc.atomic_write import write_atomic


def test_written_file_has_the_usual_permissions_and_no_leftovers(tmp_path):
    old = os.umask(0o022)
    try:
        path = write_atomic(tmp_path / "sub" / "plan.json", "{}\n")
    finally:
        os.umask(old)
    assert path.read_text() == "{}\n"
    assert (path.stat().st_mode & 0o777) == 0o644
    assert [p.name for p in path.parent.iterdir()] == ["plan.json"]

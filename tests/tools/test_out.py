# SPDX-License-Identifier: MIT
"""The tools' one output writer, snaketools.common.out: atomic (a hidden
temporary beside the target), the mode kept, a symlink followed, a device
written in place, an unrelated NAME.tmp never touched, the temporary removed
on failure; and the start-up checks of outputs."""
import errno
import importlib.util
import os
import pathlib
import stat
import subprocess
import sys
import tempfile

import pytest

from snaketools.common import exits, out


def entries(d):
    return sorted(p.name for p in pathlib.Path(d).iterdir())


def test_writes_and_leaves_no_temporary(tmp_path):
    out.write_text(tmp_path / "a.md", "hello\n")
    assert (tmp_path / "a.md").read_text() == "hello\n"
    assert entries(tmp_path) == ["a.md"]


def test_an_unrelated_name_tmp_is_never_touched(tmp_path):
    (tmp_path / "a.md.tmp").write_text("someone else's\n")
    out.write_text(tmp_path / "a.md", "new\n")
    assert (tmp_path / "a.md.tmp").read_text() == "someone else's\n"


def test_a_failure_inside_the_block_keeps_the_old_file_and_removes_the_temporary(tmp_path):
    t = tmp_path / "a.csv"
    t.write_text("precious\n")
    with pytest.raises(RuntimeError):
        with out.Output(t) as f:
            f.write("half")
            raise RuntimeError("the work failed")
    assert t.read_text() == "precious\n" and entries(tmp_path) == ["a.csv"]


def test_mode_is_kept(tmp_path):
    t = tmp_path / "a.sh"
    t.write_text("old\n")
    os.chmod(t, 0o751)
    out.write_text(t, "new\n")
    assert stat.S_IMODE(t.stat().st_mode) == 0o751


def test_a_symlink_is_followed_and_kept(tmp_path):
    real = tmp_path / "real.json"
    real.write_text("{}\n")
    link = tmp_path / "link.json"
    link.symlink_to(real)
    out.write_text(link, "[1]\n")
    assert link.is_symlink() and real.read_text() == "[1]\n"


def test_dev_null_is_written_in_place():
    out.write_text("/dev/null", "x" * 1000)
    assert os.path.exists("/dev/null") and not os.path.isfile("/dev/null")


@pytest.mark.skipif(not os.path.exists("/dev/full"), reason="no /dev/full on this system")
def test_dev_full_is_one_error_exit_4():
    with pytest.raises(exits.ToolError) as e:
        out.write_text("/dev/full", "x" * 100000)
    assert e.value.code == exits.IO and "/dev/full: cannot write" in str(e.value)


def test_staged_renames_on_success_and_removes_on_failure(tmp_path):
    t = tmp_path / "a.gif"
    with out.staged(t) as tmp:
        assert tmp.endswith(".gif") and os.path.dirname(tmp) == str(tmp_path)
        pathlib.Path(tmp).write_bytes(b"GIF89a")
    assert t.read_bytes() == b"GIF89a" and entries(tmp_path) == ["a.gif"]
    with pytest.raises(ValueError):
        with out.staged(t) as tmp:
            pathlib.Path(tmp).write_bytes(b"half")
            raise ValueError
    assert t.read_bytes() == b"GIF89a" and entries(tmp_path) == ["a.gif"]


@pytest.mark.parametrize("bad,why", [("nope/x.md", "does not exist"), (".", "is a folder")])
def test_check_target_refuses_before_the_work(tmp_path, bad, why):
    with pytest.raises(exits.ToolError) as e:
        out.check_target(tmp_path / bad, "--out")
    assert e.value.code == exits.IO and why in str(e.value) and "(--out)" in str(e.value)


# ---- the scripts that write through it ------------------------------------

ROOT = pathlib.Path(__file__).resolve().parents[2]


def script(rel):
    spec = importlib.util.spec_from_file_location(pathlib.Path(rel).stem, ROOT / rel)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def no_space(*_a, **_k):
    raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))


@pytest.mark.parametrize("where", ["mkstemp", "replace"])
def test_docs_generated_write_failure_is_one_line_exit_4_and_keeps_the_file(
        tmp_path, monkeypatch, capsys, where):
    doc = tmp_path / "a.md"
    old = "x\n<!-- BEGIN GENERATED: echo new -->\n\nold\n\n<!-- END GENERATED -->\n"
    doc.write_text(old)
    dg = script("tools/scripts/docs_generated.py")
    if where == "mkstemp":
        monkeypatch.setattr(tempfile, "mkstemp", no_space)
    else:
        monkeypatch.setattr(os, "replace", no_space)
    assert dg.main(["--write", "--root", str(tmp_path), str(doc)]) == exits.IO
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and err.startswith(f"docs_generated: {doc}: cannot write")
    assert doc.read_text() == old
    assert entries(tmp_path) == ["a.md"]
    monkeypatch.undo()
    assert dg.main(["--write", "--root", str(tmp_path), str(doc)]) == 0
    assert "\n\nnew\n\n" in doc.read_text()


def tick_rows(path):
    rows = ["calib 400000 10000 0 0"] + [f"tick {k} {300 + k} 1 200" for k in range(20)]
    path.write_text("\n".join(rows) + "\n")


def test_env_tick_budget_unwritable_report_is_one_line_exit_4(tmp_path):
    tick_rows(tmp_path / "rows.txt")
    cmd = [sys.executable, str(ROOT / "bench/target/env_tick_budget.py"),
           "--rows", f"apex={tmp_path / 'rows.txt'}"]
    missing = tmp_path / "no" / "report.txt"
    p = subprocess.run(cmd + ["--report", str(missing)], capture_output=True, text=True)
    assert p.returncode == exits.IO, p.stderr
    assert p.stderr.count("\n") == 1 and p.stderr.startswith(f"env_tick_budget: {missing}: cannot write")
    assert not missing.parent.exists()
    ok = tmp_path / "report.txt"
    p = subprocess.run(cmd + ["--report", str(ok)], capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    assert ok.read_text() == p.stdout and "apex: 20 ticks" in p.stdout


def test_env_tick_budget_failed_write_keeps_the_old_report(tmp_path, monkeypatch, capsys):
    tick_rows(tmp_path / "rows.txt")
    report = tmp_path / "report.txt"
    report.write_text("the old report\n")
    etb = script("bench/target/env_tick_budget.py")
    monkeypatch.setattr(os, "replace", no_space)
    assert etb.main(["--rows", f"apex={tmp_path / 'rows.txt'}", "--report", str(report)]) == exits.IO
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and err.startswith(f"env_tick_budget: {report}: cannot write")
    assert report.read_text() == "the old report\n"
    assert entries(tmp_path) == ["report.txt", "rows.txt"]

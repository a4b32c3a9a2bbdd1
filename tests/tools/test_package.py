# SPDX-License-Identifier: MIT
"""The tools as an installed package: the console commands of
tools/pyproject.toml (snaketools and its one alias snake-monitor) are in the
venv and answer --help, and no file of the tree edits sys.path to find
another. The subcommands' help texts: test_snaketools_help.py."""
import pathlib
import subprocess
import sys
import tomllib

ROOT = pathlib.Path(__file__).resolve().parents[2]
BIN = pathlib.Path(sys.executable).parent


def _scripts():
    with open(ROOT / "tools" / "pyproject.toml", "rb") as fh:
        return tomllib.load(fh)["project"]["scripts"]


def test_every_console_command_is_installed_and_answers_help():
    scripts = _scripts()
    assert set(scripts) == {"snaketools", "snake-monitor"}
    for name in scripts:
        exe = BIN / name
        assert exe.is_file(), f"{exe}: not installed (make venv)"
        r = subprocess.run([str(exe), "--help"], capture_output=True, text=True, timeout=60)
        assert r.returncode == 0, (name, r.stderr)
        assert r.stdout.startswith(f"usage: {name}"), (name, r.stdout[:80])


def test_the_package_is_imported_from_this_tree():
    import snaketools
    assert pathlib.Path(snaketools.__file__).resolve().parent == ROOT / "tools" / "snaketools"


def test_no_file_edits_sys_path():
    needle = "sys.path." + "insert"
    hits = [str(p.relative_to(ROOT)) for d in ("tools", "tests", "bench")
            for p in (ROOT / d).rglob("*.py") if needle in p.read_text(encoding="utf-8")]
    assert hits == []

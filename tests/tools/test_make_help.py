# SPDX-License-Identifier: MIT
"""`make help` (made from the `#   make TARGET  text` comment lines of the
Makefile and mk/*.mk, as the Makefile's header describes) lists every .PHONY
target with one line of text; an upper-case part of a listed name stands for
a family of generated targets (run-fw-NAME: run-fw-test_curve, ...)."""
import pathlib
import re
import subprocess

ROOT = pathlib.Path(__file__).resolve().parents[2]


def _make(*args):
    r = subprocess.run(["make", "--no-print-directory", "-s", *args], cwd=ROOT,
                       capture_output=True, text=True, timeout=120)
    return r


def _phony():
    # make's database (-p) without running anything (-n, -q of a phony goal)
    r = _make("-pn", "help")
    assert r.returncode == 0, r.stderr
    names = set()
    for line in r.stdout.splitlines():
        if line.startswith(".PHONY:"):
            names.update(line.split()[1:])
    return names


def _listed():
    r = _make("help")
    assert r.returncode == 0, r.stderr
    out = {}
    for line in r.stdout.splitlines():
        m = re.match(r"^make (\S+)(?: [A-Z_]+=\S+)* +(\S.*)$", line)
        assert m, f"not a help line: {line!r}"
        assert m.group(1) not in out, f"listed twice: {m.group(1)}"
        out[m.group(1)] = m.group(2)
    return out


def _pattern(name):
    """run-fw-NAME -> ^run-fw-[a-z0-9_]+$ (lower-case names are literal)."""
    parts = re.split(r"([A-Z][A-Z_]*)", name)
    return re.compile("^" + "".join("[a-z0-9_]+" if p and p.isupper() else re.escape(p)
                                    for p in parts) + "$")


def test_every_phony_target_is_in_make_help():
    phony, listed = _phony(), _listed()
    assert {"sim", "test", "bench", "help", "test-analysis", "demo-env"} <= phony
    pats = [_pattern(n) for n in listed]
    missing = sorted(t for t in phony if t not in listed and not any(p.match(t) for p in pats))
    assert missing == []
    for name, text in listed.items():
        assert text.strip(), f"make {name}: no description"


def test_plain_make_is_help():
    assert _make().stdout == _make("help").stdout

# SPDX-License-Identifier: MIT
"""`snaketools --help` lists every subcommand of the table in snaketools/cli.py
with one line, and `snaketools SUB --help` of each is whole: every option
has a description, the texts end in punctuation (nothing cut mid-sentence),
and an option with a default says so."""
import argparse
import pathlib
import re
import subprocess
import sys

import pytest

from snaketools import cli

SNAKETOOLS = pathlib.Path(sys.executable).parent / "snaketools"
ENDS = (".", ")", ":", "!", "?")


def _help(*args):
    r = subprocess.run([str(SNAKETOOLS), *args, "--help"], capture_output=True, text=True, timeout=60)
    assert r.returncode == 0, (args, r.stderr)
    return r.stdout


def test_top_help_lists_every_subcommand_with_one_line():
    out = _help()
    assert out.startswith("usage: snaketools ")
    listed = dict(re.findall(r"^  ([a-z0-9-]+)  +(\S.*)$", out.split("subcommands:", 1)[1], re.M))
    assert list(listed) == list(cli.COMMANDS)
    for name, (_, summary) in cli.COMMANDS.items():
        assert listed[name] == summary and summary.endswith("."), name


def test_no_subcommand_is_a_usage_error():
    r = subprocess.run([str(SNAKETOOLS)], capture_output=True, text=True, timeout=60)
    assert r.returncode == 2 and "subcommands:" in r.stderr and r.stdout == ""
    r = subprocess.run([str(SNAKETOOLS), "no-such-tool"], capture_output=True, text=True, timeout=60)
    assert r.returncode == 2 and "invalid choice" in r.stderr


def _options(text):
    """[option or positional, its description] for each entry of the help's
    "positional arguments:" and "options:" sections; a description joins
    its wrapped lines."""
    entries, cur, inside = [], None, False
    for line in text.splitlines():
        if line in ("positional arguments:", "options:"):
            inside, cur = True, None
        elif not inside or not line.strip():
            cur = None
        elif re.match(r"^  \S", line):
            parts = re.split(r"\s{2,}", line.strip(), maxsplit=1)
            cur = [parts[0], parts[1] if len(parts) > 1 else ""]
            entries.append(cur)
        elif line.startswith("   ") and cur is not None:
            cur[1] = (cur[1] + " " + line.strip()).strip()
        else:
            inside, cur = False, None
    return entries


@pytest.mark.parametrize("name", list(cli.COMMANDS))
def test_subcommand_help_is_whole(name):
    out = _help(name)
    assert out.startswith(f"usage: snaketools {name}"), out[:80]
    ap = cli.load(name).build_parser(f"snaketools {name}")
    # the description: present and not cut mid-sentence
    assert ap.description and ap.description.rstrip().endswith(ENDS), ap.description[-80:]
    entries = _options(out)
    assert any(flag.startswith("-h, --help") for flag, _ in entries), out
    for flag, text in entries:
        if flag.startswith("-h, --help"):
            continue                           # argparse's own line
        assert text, f"{name}: {flag} has no description"
        assert text.endswith(ENDS), f"{name}: {flag}: cut? {text!r}"
    fmt = argparse.HelpFormatter(ap.prog)
    for act in ap._actions:
        if isinstance(act, argparse._HelpAction) or act.help == argparse.SUPPRESS:
            continue
        assert act.help, f"{name}: {act.dest} has no help"
        d = act.default
        if d is None or d is False or d is argparse.SUPPRESS or act.required:
            continue
        shown = fmt._expand_help(act)
        assert "default" in shown, f"{name}: {act.option_strings or act.dest}: default {d!r} not shown"

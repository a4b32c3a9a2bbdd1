#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""Generated blocks in the docs: list them, write them, check them.

A block in a Markdown file is

    <!-- BEGIN GENERATED: COMMAND -->

    ...the stdout of COMMAND, exactly...

    <!-- END GENERATED -->

(one empty line after BEGIN and one before END, so the Markdown around
never runs into the content). COMMAND is run by /bin/sh in the top folder
of the repository, with build/bin and build/venv/bin first in PATH (so
`snakesim ...` is the program this build made). A command that starts with
`make ` runs as `make -s --no-print-directory ...`, so only what its recipe
prints is the content. The rules a command keeps
(docs/README.md, "Generated figures"):

- it is deterministic: the same build prints the same bytes (no timings,
  dates or paths outside the repository);
- it is quick: it reads what the build already made. Anything slow (QEMU
  runs, simulations) is a file made by the suite of `make test` that
  measures it, and the command only reads that file; mk/90-docs.mk lists
  each such file in DOCS_INPUTS, so `make docs` and `make test-docs`
  build what is missing first and nothing is measured twice.

    docs_generated.py --list  FILE...   every block: FILE:LINE: COMMAND
    docs_generated.py --write FILE...   run every command, rewrite the blocks
    docs_generated.py --check FILE...   run every command, compare; on a
                                        difference print a unified diff naming
                                        the file and the block, exit 1

Exit status: 0 all blocks listed / written / equal; 1 a block differs
(--check); 2 a malformed file (a BEGIN without END, an END without BEGIN,
a nested BEGIN) or a command that failed (its stderr is shown); 4 a file
--write could not rewrite (it is left as it was). The standard library and
the tools' one output writer, snaketools.common.out (stdlib only: with
PYTHONPATH=tools, as make docs runs it, no venv is needed).
"""
import argparse
import difflib
import os
import re
import subprocess
import sys

from snaketools.common import out
from snaketools.common.exits import ToolError

BEGIN = re.compile(r'^<!-- BEGIN GENERATED: (?P<cmd>.+?) -->\s*$')
END = re.compile(r'^<!-- END GENERATED -->\s*$')
TIMEOUT_S = 900


class DocError(Exception):
    """A malformed file or a failed command: exit 2."""


def parse(path, text):
    """The blocks of one file: (begin line index, end line index, command)."""
    lines = text.splitlines(keepends=True)
    blocks, open_at, cmd = [], None, None
    for i, line in enumerate(lines):
        m = BEGIN.match(line)
        if m:
            if open_at is not None:
                raise DocError(f'{path}:{i + 1}: BEGIN GENERATED inside the block of line {open_at + 1}')
            open_at, cmd = i, m.group('cmd').strip()
        elif END.match(line):
            if open_at is None:
                raise DocError(f'{path}:{i + 1}: END GENERATED without a BEGIN')
            blocks.append((open_at, i, cmd))
            open_at = None
    if open_at is not None:
        raise DocError(f'{path}:{open_at + 1}: BEGIN GENERATED without an END')
    return lines, blocks


def shell_command(cmd):
    if cmd.startswith('make '):
        return 'make -s --no-print-directory ' + cmd[len('make '):]
    return cmd


def run(path, line_no, cmd, root):
    env = dict(os.environ)
    env['PATH'] = os.pathsep.join([os.path.join(root, 'build', 'bin'),
                                   os.path.join(root, 'build', 'venv', 'bin'), env.get('PATH', '')])
    try:
        p = subprocess.run(['/bin/sh', '-c', shell_command(cmd)], cwd=root, capture_output=True,
                           text=True, timeout=TIMEOUT_S, env=env)
    except subprocess.TimeoutExpired:
        raise DocError(f'{path}:{line_no}: `{cmd}` took over {TIMEOUT_S} s')
    if p.returncode != 0:
        tail = '\n'.join(p.stderr.strip().splitlines()[-15:])
        raise DocError(f'{path}:{line_no}: `{cmd}` exited {p.returncode}' + (f'\n{tail}' if tail else ''))
    out = p.stdout
    if out and not out.endswith('\n'):
        out += '\n'
    return '\n' + out + '\n'


def regenerate(path, root):
    """(old text, new text, [(line, command, old block, new block)...])."""
    with open(path, encoding='utf-8') as f:
        text = f.read()
    lines, blocks = parse(path, text)
    out, done, pos = [], [], 0
    for b, e, cmd in blocks:
        out.extend(lines[pos:b + 1])
        old = ''.join(lines[b + 1:e])
        new = run(path, b + 1, cmd, root)
        out.append(new)
        done.append((b + 1, cmd, old, new))
        pos = e
    out.extend(lines[pos:])
    return text, ''.join(out), done


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split('\n')[0])
    mode = ap.add_mutually_exclusive_group(required=True)
    mode.add_argument('--list', action='store_true', help='print every block: FILE:LINE: COMMAND')
    mode.add_argument('--write', action='store_true', help='regenerate the blocks in place')
    mode.add_argument('--check', action='store_true', help='fail with a diff where a block differs')
    ap.add_argument('--root', default='.', help='where the commands run (default: .)')
    ap.add_argument('files', nargs='+')
    a = ap.parse_args(argv)
    root = os.path.abspath(a.root)
    n_blocks, stale = 0, 0
    try:
        for path in a.files:
            if a.list:
                with open(path, encoding='utf-8') as f:
                    for b, _e, cmd in parse(path, f.read())[1]:
                        print(f'{path}:{b + 1}: {cmd}')
                        n_blocks += 1
                continue
            text, new_text, done = regenerate(path, root)
            n_blocks += len(done)
            if a.write:
                if new_text != text:
                    out.write_bytes(path, new_text.encode('utf-8'))
                    print(f'docs: rewrote {path}')
                continue
            for line_no, cmd, old, new in done:
                if old != new:
                    stale += 1
                    sys.stdout.writelines(difflib.unified_diff(
                        old.splitlines(keepends=True), new.splitlines(keepends=True),
                        fromfile=f'{path}:{line_no} (committed)',
                        tofile=f'{path}:{line_no} ({cmd})'))
    except ToolError as e:
        print(f'docs_generated: {e}', file=sys.stderr)
        return e.code
    except (DocError, OSError) as e:
        print(f'docs_generated: {e}', file=sys.stderr)
        return 2
    if a.check:
        if stale:
            print(f'test-docs: {stale} of {n_blocks} generated blocks differ from this build '
                  f'(make docs rewrites them)')
            return 1
        print(f'test-docs: {n_blocks} generated blocks match this build')
    elif a.list:
        print(f'{n_blocks} generated blocks', file=sys.stderr)
    return 0


if __name__ == '__main__':
    sys.exit(main())

# SPDX-License-Identifier: MIT
"""Budgets of the linked Cortex-M4F images (make target-budgets, test-target-budgets,
target-budgets-md): each image people would flash, measured whole against its goals
and against the limits of the part it is meant for (docs/target.md, "Budgets of the
images"): a row reports its goal as met or MISSED by how much, and make test holds
each figure to its goal (to its limit while the goal is missed: GATED_ON_LIMIT).

Flash: what the image loads, from arm-none-eabi-size -A: .vectors, .text, .rodata,
.ARM.extab/.ARM.exidx and the load image of .data. RAM: .data + .bss + the
high-water mark of the painted stack over a whole run under QEMU (firmware/port/m4f/
startup.c paints it before main and prints "m4f: stack peak N B" after), not the
linker's heap gap or the stack region reserved. Instructions per tick (the adaptive
image): its "tick k counts ..." rows, SysTick counts x 40 under QEMU -icount shift=0,
after its calibration row (400,000 instructions must read 10,000 counts).

The adaptive image carries a test harness (the synthetic robot that makes its
frames, contacts and scans, and the semihosting output: apps/m4f_adaptive/
adaptive_robot.c, adaptive_main.c), which is not what flies. Its flash goal is held
on the controller: the same objects linked with flight_main.c instead of the harness
(--adaptive-flight, snake_adaptive_flight.elf, linked, not run); the whole image's
flash and the harness's share (the difference) are reported beside it, held to the
part's limit.

Prints the content of the block docs/target.md holds between its
"<!-- BEGIN GENERATED: make target-budgets-md -->" and "<!-- END GENERATED -->" lines
(tools/scripts/docs_generated.py's form: the content alone); --report FILE writes it
to FILE too, --write-doc FILE replaces that block in FILE, --gate exits 1 when a figure
is over what make test holds it to (each such row says "(OVER)"): its goal, or for a
measure in GATED_ON_LIMIT (a goal still missed) its limit. Exit 2 when a run fails or prints no
figure.
"""
import argparse
import re
import shlex
import statistics
import subprocess
import sys

from snaketools.common import out as atomic
from snaketools.common.exits import ToolError

KIB = 1024
BEGIN = '<!-- BEGIN GENERATED: make target-budgets-md -->'
END = '<!-- END GENERATED -->'
FLASH_SECTIONS = ('.vectors', '.text', '.rodata', '.ARM.extab', '.ARM.exidx', '.data')
RAM_SECTIONS = ('.data', '.bss')

# name, make variable of its ELF, semihosting arguments of the measured run, goals,
# limits (None: reported, no goal / no limit). The adaptive image runs 3000 ticks (30 s;
# its map fills within seconds), the demo its 300-tick scenario, the joint node its 400
# ticks with the bus blackout. The adaptive controller's limits are the STM32G431's top
# of the class (128 KiB flash, 32 KiB RAM) and 170,000 instructions per tick (10 % of a
# 10-ms period at 170 MHz, one cycle per instruction); the others' limits are their goals.
# make test holds each measure to its goal, but those in GATED_ON_LIMIT (a goal still
# missed, docs/target.md says why) to their limit.
IMAGES = (
    ('adaptive', 'snake_adaptive', ['--ticks', '3000'],
     dict(flash=32 * KIB, ram=8 * KIB, insn=50000), dict(flash=128 * KIB, ram=32 * KIB, insn=170000)),
    ('demo', 'snake_demo', ['--ticks', '300'], dict(flash=24 * KIB, ram=None, insn=None),
     dict(flash=24 * KIB, ram=None, insn=None)),
    ('joint', 'snake_joint', ['--ticks', '400'], dict(flash=12 * KIB, ram=2 * KIB, insn=None),
     dict(flash=12 * KIB, ram=2 * KIB, insn=None)),
)
GATED_ON_LIMIT = {('adaptive', 'insn')}
# The adaptive image's flash goal is the controller's (its flight link, --adaptive-flight),
# held to the goal; the whole image (the controller and its test harness) has no goal and
# is held to the part's limit.
TITLES = {
    'adaptive': 'adaptive controller (N = 20): planar library, environment generator, '
                'controller node, port, application',
    'demo': 'plain controller demo (apps/m4f_demo)',
    'joint': 'joint node (apps/m4f_joint)',
}


class Failed(Exception):
    pass


def sections(size_tool, elf):
    out = subprocess.run([size_tool, '-A', elf], capture_output=True, text=True, check=True).stdout
    sec = {}
    for line in out.splitlines():
        w = line.split()
        if len(w) == 3 and w[1].isdigit():
            sec[w[0]] = int(w[1])
    return sec


def run_image(qemu, elf, name, args):
    cmd = shlex.split(qemu)
    cmd[-1] += ',' + ','.join(f'arg={x}' for x in [name] + args)
    p = subprocess.run(cmd + ['-kernel', elf], capture_output=True, text=True, timeout=900,
                       stdin=subprocess.DEVNULL)
    if p.returncode != 0:
        raise Failed(f'{name}: QEMU exit {p.returncode}: {p.stderr.strip()[-300:]}')
    m = re.search(r'^m4f: stack peak (\d+) B$', p.stderr, re.M)
    if not m:
        raise Failed(f'{name}: no "m4f: stack peak" line on stderr')
    return p.stdout, int(m.group(1))


def insn_per_tick(name, stdout):
    calib, counts = None, []
    for line in stdout.splitlines():
        w = line.split()
        if w and w[0] == 'calib':
            calib = (int(w[1]), int(w[2]))
        elif w and w[0] == 'tick':
            counts.append(int(w[2]))
    if calib is None or calib[1] * 40 != calib[0]:
        raise Failed(f'{name}: calibration {calib}: not 400000 instructions = 10000 counts')
    if not counts:
        raise Failed(f'{name}: no tick rows')
    return max(counts) * 40, round(statistics.median(counts) * 40)


def measure(a):
    rows = []
    for key, stem, args, goal, limit in IMAGES:
        elf = getattr(a, key)
        sec = sections(a.size, elf)
        flash = sum(sec.get(s, 0) for s in FLASH_SECTIONS)
        static = sum(sec.get(s, 0) for s in RAM_SECTIONS)
        stdout, stack = run_image(a.qemu, elf, stem, args)
        insn = insn_per_tick(stem, stdout) if goal['insn'] else None
        rows.append(dict(key=key, flash=flash, static=static, stack=stack, ram=static + stack,
                         insn=insn, goal=goal, limit=limit))
        if key == 'adaptive':
            fsec = sections(a.size, a.adaptive_flight)
            rows[-1]['flash_ctrl'] = sum(fsec.get(s, 0) for s in FLASH_SECTIONS)
    return rows


def table(rows):
    """The generated block's lines (without the two marker lines) and the rows over a limit."""
    out = ['| image | measure | used | goal | against the goal | limit | make test holds it to |',
           '| --- | --- | ---: | ---: | --- | ---: | --- |']
    over = []

    def line(key, measure, what, used, goal, limit, unit=' B'):
        def fig(v):
            return '-' if v is None else f'{v:,}{unit}'
        if goal is None:
            verdict = '-'
        elif used <= goal:
            verdict = 'met'
        else:
            verdict = f'MISSED by {used - goal:,}{unit}'
        held = limit if (key, measure) in GATED_ON_LIMIT or goal is None else goal
        out_of = held is not None and used > held
        tier = '-' if held is None else ('the limit' if held is limit and held != goal else 'the goal')
        out.append(f'| {key} | {what} | {used:,}{unit} | {fig(goal)} | {verdict} | '
                   f'{fig(limit)} | {tier}{" (OVER)" if out_of else ""} |')
        if out_of:
            over.append(f'{key} {what.split(" ")[0]}')
    for r in rows:
        g, lim = r['goal'], r['limit']
        if 'flash_ctrl' in r:
            line(r['key'], 'flash', 'flash (the controller: its flight link, without the test harness)',
                 r['flash_ctrl'], g['flash'], lim['flash'])
            line(r['key'], 'image', f'image flash (whole, with the test harness: '
                 f'{r["flash"] - r["flash_ctrl"]:,} B more than the flight link)', r['flash'], None, lim['flash'])
        else:
            line(r['key'], 'flash', 'flash', r['flash'], g['flash'], lim['flash'])
        line(r['key'], 'ram', f'RAM (.data + .bss {r["static"]:,} B + stack peak {r["stack"]:,} B)',
             r['ram'], g['ram'], lim['ram'])
        if r['insn']:
            line(r['key'], 'insn', f'instructions per tick, max (median {r["insn"][1]:,})', r['insn'][0],
                 g['insn'], lim['insn'], unit='')
    out.append('')
    for r in rows:
        out.append(f'- {r["key"]}: {TITLES[r["key"]]}')
    out.append('')
    out.append('Flash: vectors, code, read-only data and the load image of .data. RAM: .data + .bss + the '
               'painted stack\'s high-water mark of the whole run under QEMU. make test fails when a '
               'figure is over what it is held to: its goal, or its limit while the goal is missed. '
               'The adaptive flash goal is held on the controller (snake_adaptive_flight.elf: the same '
               'controller, port and libraries with flight_main.c in place of the synthetic robot and the '
               'semihosting output, which are the test harness, not what flies); the whole image, '
               'harness included, is reported and held to the part\'s limit.')
    return out, over


def write_doc(path, block):
    with open(path) as f:
        text = f.read()
    i = text.find(BEGIN)
    j = text.find(END, i) if i >= 0 else -1
    if i < 0 or j < i:
        raise Failed(f'{path}: no "{BEGIN}" ... "{END}" block')
    new = text[:i] + BEGIN + '\n\n' + '\n'.join(block) + '\n\n' + text[j:]
    atomic.write_text(path, new, '--write-doc')


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument('--qemu', required=True)
    ap.add_argument('--size', default='arm-none-eabi-size')
    ap.add_argument('--adaptive', required=True, help='snake_adaptive.elf')
    ap.add_argument('--adaptive-flight', required=True,
                    help='snake_adaptive_flight.elf (the controller without the test harness)')
    ap.add_argument('--demo', required=True, help='snake_demo.elf')
    ap.add_argument('--joint', required=True, help='snake_joint.elf')
    ap.add_argument('--report', help='the block, also to this file')
    ap.add_argument('--markdown', action='store_true', help='print only the generated block')
    ap.add_argument('--write-doc', help='replace the generated block in this Markdown file')
    ap.add_argument('--gate', action='store_true', help='exit 1 when a figure is over what it is held to')
    a = ap.parse_args()
    try:
        block, over = table(measure(a))
        if a.report:
            atomic.write_text(a.report, '\n'.join(block) + '\n', '--report')
        if a.write_doc:
            write_doc(a.write_doc, block)
    except (Failed, subprocess.SubprocessError, OSError, ToolError) as e:
        print(f'snaketools.target.images: {e}', file=sys.stderr)
        return 2
    print('\n'.join(block))
    if not a.markdown:
        verdict = 'over: ' + ', '.join(over) if over else 'every image within what it is held to'
        print(f'target budgets: {verdict}', file=sys.stderr)
    if a.gate and over:
        return 1
    return 0


if __name__ == '__main__':
    sys.exit(main())

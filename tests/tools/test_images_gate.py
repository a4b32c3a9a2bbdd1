# SPDX-License-Identifier: MIT
"""The image budgets' verdicts (snaketools.target.images.table): a figure over
its goal is OVER (make test fails), but a measure in GATED_ON_LIMIT is held
to its limit while its goal is missed; the row says which it is held to. The
adaptive flash goal is the controller's (its flight link); the whole image,
test harness included, is reported and held to the limit."""
from snaketools.target import images


def adaptive(flash, insn, ram=6000, harness=3000):
    """flash: the controller's (the flight link); the whole image has the harness too."""
    _, _, _, goal, limit = images.IMAGES[0]
    return dict(key='adaptive', flash=flash + harness, flash_ctrl=flash, static=ram - 1000,
                stack=1000, ram=ram, insn=(insn, insn // 2), goal=goal, limit=limit)


def joint(flash):
    _, _, _, goal, limit = images.IMAGES[2]
    return dict(key='joint', flash=flash, static=100, stack=800, ram=900, insn=None, goal=goal,
                limit=limit)


def test_flash_over_its_goal_fails():
    out, over = images.table([joint(13000)])
    assert over == ['joint flash']
    assert '| joint | flash | 13,000 B | 12,288 B | MISSED by 712 B | 12,288 B | the goal (OVER) |' in out


def test_adaptive_flash_is_held_to_its_goal():
    assert ('adaptive', 'flash') not in images.GATED_ON_LIMIT
    out, over = images.table([adaptive(32768, 40000)])
    assert over == []
    out, over = images.table([adaptive(33000, 40000)])
    assert over == ['adaptive flash']
    assert any('| 33,000 B | 32,768 B | MISSED by 232 B | 131,072 B | the goal (OVER) |' in r for r in out)
    out, over = images.table([adaptive(132000, 40000, harness=0)])
    assert over == ['adaptive flash', 'adaptive image']


def test_instructions_missed_are_held_to_the_limit():
    assert ('adaptive', 'insn') in images.GATED_ON_LIMIT
    out, over = images.table([adaptive(30000, 60000)])
    assert over == []
    assert any('| 60,000 | 50,000 | MISSED by 10,000 | 170,000 | the limit |' in r for r in out)
    out, over = images.table([adaptive(30000, 171000)])
    assert over == ['adaptive instructions']


def test_adaptive_ram_is_held_to_its_goal():
    assert ('adaptive', 'ram') not in images.GATED_ON_LIMIT
    out, over = images.table([adaptive(30000, 40000, ram=8192)])
    assert over == []
    assert any('| 8,192 B | 8,192 B | met | 32,768 B | the goal |' in r for r in out)
    out, over = images.table([adaptive(30000, 40000, ram=8193)])
    assert over == ['adaptive RAM']
    assert any('| 8,193 B | 8,192 B | MISSED by 1 B | 32,768 B | the goal (OVER) |' in r for r in out)


def test_adaptive_flash_goal_is_the_controllers_the_whole_image_is_reported():
    out, over = images.table([adaptive(32000, 40000, harness=3000)])
    assert over == []
    ctrl = [r for r in out if r.startswith('| adaptive | flash (the controller')]
    whole = [r for r in out if r.startswith('| adaptive | image flash (whole')]
    assert len(ctrl) == 1 and '| 32,000 B | 32,768 B | met |' in ctrl[0]
    assert len(whole) == 1 and '3,000 B more than the flight link' in whole[0]
    assert '| 35,000 B | - | - | 131,072 B | the limit |' in whole[0]
    out, over = images.table([adaptive(32000, 40000, harness=100000)])
    assert over == ['adaptive image']

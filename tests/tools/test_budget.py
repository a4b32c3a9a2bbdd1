# SPDX-License-Identifier: MIT
"""The bus budget (snaketools.can.budget): exact stuffing lies between no
stuffing and the worst case, a frame of zeros stuffs the most, and the
table says where classical CAN exceeds 50 % and FD does not."""
import random

from snaketools.can import budget


def test_exact_stuffing_within_bounds():
    r = random.Random(3)
    for _ in range(500):
        n = r.randrange(9)
        data = bytes(r.randrange(256) for _ in range(n))
        bits = budget.stuffed_bits_classic(r.randrange(0x800), data)
        assert 47 + 8 * n <= bits <= budget.classic_bits_worst(n)


def test_zeros_stuff_more_than_alternating():
    zeros = budget.stuffed_bits_classic(0x000, bytes(8))
    alt = budget.stuffed_bits_classic(0x555, bytes([0x55] * 8))
    assert zeros > alt
    assert 47 + 64 <= alt <= 47 + 64 + 3  # 0101... stuffs only in the CRC
    assert zeros <= budget.classic_bits_worst(8) == 135


def test_table_flags_classic_and_fd():
    rows = {(r["links"], r["bus"]): r for r in budget.table([10, 20, 64], 100.0)}
    assert rows[(10, "classic 500k")]["load_pct"] < 50
    assert rows[(20, "classic 500k")]["load_pct"] > 50
    assert rows[(20, "classic 1000k")]["load_pct"] < 50
    assert rows[(64, "classic 1000k")]["load_pct"] > 100
    assert rows[(64, "FD 1000k/5M")]["load_pct"] < 50
    assert rows[(64, "classic 500k")]["frames_per_s"] == 8530

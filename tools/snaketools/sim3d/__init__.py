# SPDX-License-Identifier: MIT
"""Analysis and figures for the 3-D MuJoCo simulator build/bin/snakesim3d (docs/sim3d.md)."""

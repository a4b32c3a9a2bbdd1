# SPDX-License-Identifier: MIT
"""The bus monitor of the joint-reference protocol (firmware/can/snake.dbc)."""

# SPDX-License-Identifier: MIT
"""Cortex-M4F budget (budget), static stack (stack) and instruction profile (profile) of the target build."""

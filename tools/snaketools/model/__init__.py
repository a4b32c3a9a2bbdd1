# SPDX-License-Identifier: MIT
"""The numpy twin (twin) of the host simulator's planar snake model (1)."""

# SPDX-License-Identifier: MIT
"""Studies at scale (docs/studies.md): sweeps of the simulators described by
TOML files in studies/, run as Dask tasks, stored per run in SQLite, resumed,
summarised (snaketools study); and Optuna tuning of generator options over
training seeds with held-out evaluation seeds (snaketools tune)."""

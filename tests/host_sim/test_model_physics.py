# SPDX-License-Identifier: MIT
"""Physics checks of the numpy twin (the C model has the same checks in
tests/host_sim/test_model.c)."""

import numpy as np

from snaketools.model import twin as sm


def _state(seed, n):
    rng = np.random.default_rng(seed)
    return np.concatenate([rng.uniform(-1, 1, n), [0.0, 0.0],
                           rng.uniform(-2, 2, n), rng.uniform(-0.3, 0.3, 2)])


def test_momentum_and_energy_conserved_without_friction():
    n = 6
    mdl = sm.Model(sm.Params(n=n, friction=sm.VISCOUS, c_t=0.0, c_n=0.0))
    u = np.zeros(n - 1)
    for step in (sm.step_ode3, sm.step_rk4):
        x = _state(1, n)
        e0, p0 = mdl.kinetic_energy(x), x[2 * n + 2:].copy()
        for i in range(2000):
            x = step(mdl.rhs, i * 2e-3, x, u, 2e-3)
        np.testing.assert_allclose(x[2 * n + 2:], p0, atol=1e-13)
        assert abs(mdl.kinetic_energy(x) - e0) < 1e-3 * e0


def test_viscous_energy_never_increases():
    n = 6
    mdl = sm.Model(sm.Params(n=n, friction=sm.VISCOUS))
    u = np.zeros(n - 1)
    x = _state(2, n)
    e_prev = e0 = mdl.kinetic_energy(x)
    for i in range(1000):
        x = sm.step_ode3(mdl.rhs, i * 5e-3, x, u, 5e-3)
        e = mdl.kinetic_energy(x)
        assert e <= e_prev * (1 + 1e-12)
        e_prev = e
    assert e_prev < 0.5 * e0


def test_integrator_orders():
    n = 5
    mdl = sm.Model(sm.Params(n=n, friction=sm.VISCOUS))
    x0 = _state(3, n)
    u = np.full(n - 1, 0.02)

    def integrate(step, k):
        x, h = x0.copy(), 0.5 / k
        for i in range(k):
            x = step(mdl.rhs, i * h, x, u, h)
        return x

    ref = integrate(sm.step_rk4, 4000)
    for step, lo, hi in ((sm.step_ode3, 6, 10), (sm.step_rk4, 12, 20)):
        e = [np.max(np.abs(integrate(step, k) - ref)) for k in (25, 50, 100)]
        assert lo < e[0] / e[1] < hi
        assert lo < e[1] / e[2] < hi

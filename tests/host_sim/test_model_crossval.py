# SPDX-License-Identifier: MIT
"""Cross-validation of the C model (build/lib/libsnakemodel.so, via ctypes)
against the independent numpy twin snaketools.model.twin."""
import ctypes
import os
import pathlib

import numpy as np
import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]
from snaketools.model import twin as sm

LIB = os.environ.get("SNAKE_MODEL_LIB", str(ROOT / "build" / "lib" / "libsnakemodel.so"))


class CParams(ctypes.Structure):
    _fields_ = [("n", ctypes.c_int), ("l", ctypes.c_double), ("m", ctypes.c_double),
                ("J", ctypes.c_double), ("g", ctypes.c_double), ("friction", ctypes.c_int),
                ("mu_t", ctypes.c_double), ("mu_n", ctypes.c_double),
                ("c_t", ctypes.c_double), ("c_n", ctypes.c_double),
                ("coulomb_eps", ctypes.c_double), ("solver", ctypes.c_int)]


DP = ctypes.POINTER(ctypes.c_double)


@pytest.fixture(scope="module")
def lib():
    if not os.path.exists(LIB):
        pytest.fail(f"{LIB} not built (make sim-model-lib)")
    c = ctypes.CDLL(LIB)
    c.snake_model_params_default.argtypes = [ctypes.POINTER(CParams), ctypes.c_int]
    c.snake_model_params_check.argtypes = [ctypes.POINTER(CParams)]
    c.snake_model_rhs.argtypes = [ctypes.POINTER(CParams), ctypes.c_double, DP, DP, DP]
    c.snake_model_positions.argtypes = [ctypes.POINTER(CParams), DP, DP, DP]
    c.snake_model_velocities.argtypes = [ctypes.POINTER(CParams), DP, DP, DP]
    c.snake_model_kinetic_energy.argtypes = [ctypes.POINTER(CParams), DP]
    c.snake_model_kinetic_energy.restype = ctypes.c_double
    c.snake_integrate_step.argtypes = [ctypes.c_int, ctypes.POINTER(CParams), ctypes.c_double,
                                       DP, DP, ctypes.c_double, DP]
    return c


def ptr(a):
    return a.ctypes.data_as(DP)


def cparams(lib, n, friction, eps=1e-3, solver=0):
    p = CParams()
    assert lib.snake_model_params_default(ctypes.byref(p), n) == 0
    p.friction = friction
    p.coulomb_eps = eps
    p.solver = solver
    return p


def np_model(n, friction, eps=1e-3):
    return sm.Model(sm.Params(n=n, friction=friction, coulomb_eps=eps))


def random_state(rng, n):
    x = np.concatenate([rng.uniform(-np.pi, np.pi, n), rng.uniform(-1, 1, 2),
                        rng.uniform(-3, 3, n), rng.uniform(-0.5, 0.5, 2)])
    u = rng.uniform(-2, 2, n - 1)
    return x, u


def c_rhs(lib, p, x, u):
    dx = np.zeros_like(x)
    st = lib.snake_model_rhs(ctypes.byref(p), 0.0, ptr(x), ptr(u), ptr(dx))
    assert st == 0
    return dx


def rel_err(a, b):
    return np.max(np.abs(a - b)) / np.max(np.abs(b))


def test_params_layout_matches(lib):
    p = cparams(lib, 10, sm.COULOMB)
    q = sm.Params(n=10)
    assert (p.n, p.l, p.m, p.J, p.g, p.mu_t, p.mu_n, p.c_t, p.c_n) == \
        (q.n, q.l, q.m, pytest.approx(q.J, rel=1e-15), q.g, q.mu_t, q.mu_n, q.c_t, q.c_n)
    assert lib.snake_model_params_check(ctypes.byref(p)) == 0
    p.l = float("nan")
    assert lib.snake_model_params_check(ctypes.byref(p)) < 0


@pytest.mark.parametrize("friction", [sm.COULOMB, sm.VISCOUS])
@pytest.mark.parametrize("n", [2, 3, 10, 33, 64, 100])
@pytest.mark.parametrize("solver", [0, 1])
def test_rhs_c_vs_numpy(lib, n, friction, solver):
    rng = np.random.default_rng(1000 * n + 10 * friction + solver)
    p = cparams(lib, n, friction, solver=solver)
    mdl = np_model(n, friction)
    for _ in range(5):
        x, u = random_state(rng, n)
        assert rel_err(c_rhs(lib, p, x, u), mdl.rhs(0.0, x, u)) < 1e-9


@pytest.mark.parametrize("eps", [0.0, 1e-4, 1e-2])
def test_coulomb_eps_c_vs_numpy(lib, eps):
    rng = np.random.default_rng(7)
    n = 12
    p = cparams(lib, n, sm.COULOMB, eps=eps)
    mdl = np_model(n, sm.COULOMB, eps=eps)
    x, u = random_state(rng, n)
    assert rel_err(c_rhs(lib, p, x, u), mdl.rhs(0.0, x, u)) < 1e-9


def test_kinematics_and_energy_c_vs_numpy(lib):
    rng = np.random.default_rng(3)
    n = 17
    p = cparams(lib, n, sm.VISCOUS)
    mdl = np_model(n, sm.VISCOUS)
    x, _ = random_state(rng, n)
    X, Y, dX, dY = (np.zeros(n) for _ in range(4))
    assert lib.snake_model_positions(ctypes.byref(p), ptr(x), ptr(X), ptr(Y)) == 0
    assert lib.snake_model_velocities(ctypes.byref(p), ptr(x), ptr(dX), ptr(dY)) == 0
    Xn, Yn = mdl.positions(x)
    dXn, dYn = mdl.velocities(x)
    np.testing.assert_allclose(X, Xn, rtol=0, atol=1e-12)
    np.testing.assert_allclose(Y, Yn, rtol=0, atol=1e-12)
    np.testing.assert_allclose(dX, dXn, rtol=0, atol=1e-12)
    np.testing.assert_allclose(dY, dYn, rtol=0, atol=1e-12)
    assert lib.snake_model_kinetic_energy(ctypes.byref(p), ptr(x)) == \
        pytest.approx(mdl.kinetic_energy(x), rel=1e-12)


@pytest.mark.parametrize("method,name", [(0, "ode3"), (1, "rk4")])
@pytest.mark.parametrize("friction", [sm.COULOMB, sm.VISCOUS])
def test_integrator_step_c_vs_numpy(lib, method, name, friction):
    rng = np.random.default_rng(11 + method)
    n = 10
    p = cparams(lib, n, friction)
    mdl = np_model(n, friction)
    x, u = random_state(rng, n)
    xc = np.zeros_like(x)
    assert lib.snake_integrate_step(method, ctypes.byref(p), 0.0, ptr(x), ptr(u), 1e-3, ptr(xc)) == 0
    xn = sm.STEPPERS[name](mdl.rhs, 0.0, x, u, 1e-3)
    assert rel_err(xc, xn) < 1e-9


def test_closed_loop_c_vs_numpy(lib):
    """Two seconds of serpenoid + PD, ode3 at 0.01 s, viscous (smooth): the
    two implementations stay together."""
    n = 8
    p = cparams(lib, n, sm.VISCOUS)
    mdl = np_model(n, sm.VISCOUS)
    x = np.zeros(2 * n + 4)
    for i in range(200):
        t = i * 0.01
        u = sm.serpenoid_pd(x, t, n)
        xo = np.zeros_like(x)
        assert lib.snake_integrate_step(0, ctypes.byref(p), t, ptr(x), ptr(u), 0.01, ptr(xo)) == 0
        x = xo
    xn = sm.run(mdl, 2.0, dt=0.01)
    assert np.max(np.abs(x - xn)) < 1e-9
    assert x[n] > 0.01  # it moved forward

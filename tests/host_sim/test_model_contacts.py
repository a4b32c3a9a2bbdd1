# SPDX-License-Identifier: MIT
"""Obstacles in model (1) (host_sim/model/world.h, docs/obstacles.md): the C
contact law and its broad phase against the numpy twin's brute force, a link
pressed on pegs by a known load settling at the law's penetration, and energy
conservation sliding on frictionless pegs."""
import ctypes
import os
import pathlib

import numpy as np
import pytest

from snaketools.model import twin as sm

ROOT = pathlib.Path(__file__).resolve().parents[2]
LIB = os.environ.get("SNAKE_MODEL_LIB", str(ROOT / "build" / "lib" / "libsnakemodel.so"))
DP = ctypes.POINTER(ctypes.c_double)
IP = ctypes.POINTER(ctypes.c_int)


class CParams(ctypes.Structure):
    _fields_ = [("n", ctypes.c_int), ("l", ctypes.c_double), ("m", ctypes.c_double),
                ("J", ctypes.c_double), ("g", ctypes.c_double), ("friction", ctypes.c_int),
                ("mu_t", ctypes.c_double), ("mu_n", ctypes.c_double),
                ("c_t", ctypes.c_double), ("c_n", ctypes.c_double),
                ("coulomb_eps", ctypes.c_double), ("solver", ctypes.c_int)]


class CContact(ctypes.Structure):
    _fields_ = [("r_link", ctypes.c_double), ("k", ctypes.c_double), ("c", ctypes.c_double),
                ("mu", ctypes.c_double), ("eps", ctypes.c_double)]


class CLinkContact(ctypes.Structure):
    _fields_ = [("n", ctypes.c_int), ("f", ctypes.c_double), ("side", ctypes.c_double),
                ("s", ctypes.c_double), ("depth", ctypes.c_double)]


@pytest.fixture(scope="module")
def lib():
    if not os.path.exists(LIB):
        pytest.fail(f"{LIB} not built (make sim-model-lib)")
    c = ctypes.CDLL(LIB)
    c.snake_model_params_default.argtypes = [ctypes.POINTER(CParams), ctypes.c_int]
    c.snake_world_sizeof.restype = ctypes.c_ulong
    c.snake_world_cells_needed.argtypes = [DP, ctypes.c_int, ctypes.c_double]
    c.snake_world_cells_needed.restype = ctypes.c_long
    c.snake_world_init.argtypes = [ctypes.c_void_p, ctypes.POINTER(CContact), DP, ctypes.c_int,
                                   DP, ctypes.c_int, ctypes.c_double, IP, ctypes.c_long, IP]
    c.snake_model_rhs_world.argtypes = [ctypes.POINTER(CParams), ctypes.c_void_p,
                                        ctypes.c_double, DP, DP, DP]
    c.snake_model_contact_forces.argtypes = [ctypes.POINTER(CParams), ctypes.c_void_p, DP, DP,
                                             DP, DP]
    c.snake_model_contacts.argtypes = [ctypes.POINTER(CParams), ctypes.c_void_p, DP,
                                       ctypes.POINTER(CLinkContact), DP, DP]
    c.snake_model_kinetic_energy.argtypes = [ctypes.POINTER(CParams), DP]
    c.snake_model_kinetic_energy.restype = ctypes.c_double
    c.snake_integrate_substeps_world.argtypes = [ctypes.c_int, ctypes.POINTER(CParams),
                                                 ctypes.c_void_p, ctypes.c_double, DP, DP,
                                                 ctypes.c_double, ctypes.c_int, DP]
    return c


def ptr(a):
    return a.ctypes.data_as(DP)


class CWorld:
    """A C world and the arrays it keeps by reference."""

    def __init__(self, lib, tw: sm.World, cell=0.26):
        self.pegs = np.ascontiguousarray(tw.pegs, dtype=float)
        self.walls = np.ascontiguousarray(tw.walls, dtype=float)
        self.cp = CContact(tw.r_link, tw.k, tw.c, tw.mu, tw.eps)
        npg = len(self.pegs)
        need = lib.snake_world_cells_needed(ptr(self.pegs), npg, cell)
        assert need > 0
        self.cells = np.zeros(need, dtype=np.intc)
        self.items = np.zeros(max(npg, 1), dtype=np.intc)
        self.buf = ctypes.create_string_buffer(lib.snake_world_sizeof())
        st = lib.snake_world_init(self.buf, ctypes.byref(self.cp), ptr(self.pegs), npg,
                                  ptr(self.walls), len(self.walls), cell,
                                  self.cells.ctypes.data_as(IP), need,
                                  self.items.ctypes.data_as(IP))
        assert st == 0


def cparams(lib, n, friction=sm.COULOMB, solver=0, g=9.81, mu=(0.1, 1.0)):
    p = CParams()
    assert lib.snake_model_params_default(ctypes.byref(p), n) == 0
    p.friction, p.solver, p.g, p.mu_t, p.mu_n = friction, solver, g, mu[0], mu[1]
    return p


def body_world(rng, mdl, x, n_extra=40, mu=0.0):
    """Pegs and a wall placed so that several links touch them at x."""
    X, Y = mdl.positions(x)
    th = x[:mdl.p.n]
    pegs = []
    for k in rng.choice(mdl.p.n, size=min(mdl.p.n, 6), replace=False):
        sig = rng.uniform(-0.1, 0.1)
        side = rng.choice([-1.0, 1.0])
        R = rng.uniform(0.01, 0.08)
        d = 0.03 + R - rng.uniform(0.0005, 0.004)
        nl = np.array([-np.sin(th[k]), np.cos(th[k])])
        c = np.array([X[k], Y[k]]) + sig * np.array([np.cos(th[k]), np.sin(th[k])]) + side * d * nl
        pegs.append([c[0], c[1], R])
    for _ in range(n_extra):  # far and near ones for the broad phase
        pegs.append([rng.uniform(-3, 3), rng.uniform(-3, 3), rng.uniform(0.01, 0.08)])
    k = int(rng.integers(mdl.p.n))
    nl = np.array([-np.sin(th[k]), np.cos(th[k])])
    a = np.array([X[k], Y[k]]) + 0.032 * nl
    t = np.array([np.cos(th[k] + 0.2), np.sin(th[k] + 0.2)])
    walls = [[*(a - 0.5 * t), *(a + 0.5 * t), 0.0]]
    return sm.World(pegs=np.array(pegs), walls=np.array(walls), mu=mu, c=3.0)


def random_state(rng, n):
    th = np.cumsum(rng.uniform(-0.5, 0.5, n))
    x = np.concatenate([th, rng.uniform(-0.5, 0.5, 2), rng.uniform(-3, 3, n),
                        rng.uniform(-0.5, 0.5, 2)])
    return x, rng.uniform(-2, 2, n - 1)


@pytest.mark.parametrize("n", [2, 5, 10, 33])
@pytest.mark.parametrize("solver", [0, 1])
@pytest.mark.parametrize("mu", [0.0, 0.3])
def test_rhs_with_contacts_c_vs_numpy(lib, n, solver, mu):
    rng = np.random.default_rng(100 * n + 10 * solver + int(10 * mu))
    p = cparams(lib, n, solver=solver)
    mdl = sm.Model(sm.Params(n=n))
    touched = 0
    for _ in range(5):
        x, u = random_state(rng, n)
        tw = body_world(rng, mdl, x, mu=mu)
        cw = CWorld(lib, tw)
        fx, fy, tau = np.zeros(n), np.zeros(n), np.zeros(n)
        assert lib.snake_model_contact_forces(ctypes.byref(p), cw.buf, ptr(x), ptr(fx),
                                              ptr(fy), ptr(tau)) == 0
        nfx, nfy, ntau, depth = mdl.contact_forces(x, tw)
        scale = max(np.max(np.abs(nfx)), np.max(np.abs(nfy)), 1e-9)
        assert np.max(np.abs(fx - nfx)) / scale < 1e-9
        assert np.max(np.abs(fy - nfy)) / scale < 1e-9
        assert np.max(np.abs(tau - ntau)) / scale < 1e-9
        touched += int(depth > 0)
        dx = np.zeros_like(x)
        assert lib.snake_model_rhs_world(ctypes.byref(p), cw.buf, 0.0, ptr(x), ptr(u), ptr(dx)) == 0
        ref = mdl.rhs_world(0.0, x, u, tw)
        assert np.max(np.abs(dx - ref)) / np.max(np.abs(ref)) < 1e-9
    assert touched == 5  # the states really had contacts


def test_contact_never_pulls_and_sensing(lib):
    """A link leaving a peg fast: the damped law would pull, it must give 0."""
    n = 2
    p = cparams(lib, n, g=0.0)
    x = np.zeros(2 * n + 4)
    x[2 * n + 3] = 5.0  # moving up (+y) fast, away from a peg below
    tw = sm.World(pegs=np.array([[-0.1, -0.03 - 0.02 + 0.001, 0.02]]), c=5.0)
    cw = CWorld(lib, tw)
    out = (CLinkContact * n)()
    e, dmax = np.zeros(1), np.zeros(1)
    assert lib.snake_model_contacts(ctypes.byref(p), cw.buf, ptr(x), out, ptr(e), ptr(dmax)) == 0
    assert out[0].n == 1 and out[1].n == 0
    assert out[0].f == 0.0  # k delta (1 + c ddelta) < 0 is clipped
    assert out[0].side == -1.0  # the peg is on the right of a link pointing +x
    assert dmax[0] == pytest.approx(0.001, abs=1e-12)
    x[2 * n + 3] = -0.01  # now pressing
    assert lib.snake_model_contacts(ctypes.byref(p), cw.buf, ptr(x), out, ptr(e), ptr(dmax)) == 0
    assert out[0].f == pytest.approx(tw.k * 0.001 * (1 + 5.0 * 0.01), rel=1e-9)
    assert out[0].s == pytest.approx(0.0, abs=1e-12)  # peg under the link's centre
    assert e[0] == pytest.approx(0.5 * tw.k * 0.001 ** 2, rel=1e-9)


def test_press_settles_at_law_penetration(lib):
    """N = 2 bent by a joint torque u against three pegs (two under the
    outer ends at +-a from the joint, one above the joint): statics give
    F = u / a at each outer peg, so delta = u / (a k)."""
    n, u0, a, k = 2, 2.0, 0.15, 2.0e4
    p = cparams(lib, n, friction=sm.VISCOUS, g=9.81)
    p.c_t, p.c_n = 5.0, 5.0
    R, rl = 0.02, 0.03
    pegs = np.array([[-a, -(rl + R), R], [a, -(rl + R), R], [0.0, rl + R, R]])
    tw = sm.World(pegs=pegs, k=k, c=5.0)
    cw = CWorld(lib, tw)
    x = np.zeros(2 * n + 4)
    u = np.array([u0])
    for _ in range(400):  # 4 s
        assert lib.snake_integrate_substeps_world(0, ctypes.byref(p), cw.buf, 0.0, ptr(x), ptr(u),
                                                  0.01, 10, ptr(x)) == 0
    out = (CLinkContact * n)()
    assert lib.snake_model_contacts(ctypes.byref(p), cw.buf, ptr(x), out, None, None) == 0
    # link 1 (tail) holds the peg under its outer end and half of the joint peg
    expect = u0 / (a * k)
    mdl = sm.Model(sm.Params(n=n))
    fx, fy, tau, _ = mdl.contact_forces(x, tw)
    depth_outer = [rl + R - np.hypot(*(np.array(mdl.positions(x))[:, i] + s * np.array(
        [np.cos(x[i]), np.sin(x[i])]) - pegs[i, :2])) for i, s in ((0, -0.05), (1, 0.05))]
    assert depth_outer[0] == pytest.approx(expect, rel=0.02)
    assert depth_outer[1] == pytest.approx(expect, rel=0.02)
    assert abs(x[2 * n + 2]) + abs(x[2 * n + 3]) < 1e-6  # at rest


def test_energy_conserved_sliding_on_frictionless_pegs(lib):
    """Ground friction off (g = 0), frictionless undamped pegs (mu = c = 0):
    kinetic + elastic energy is conserved while the body slides along a row
    of pegs it presses on; drift within 0.1 % over 1 s at h = 0.1 ms."""
    n = 4
    p = cparams(lib, n, g=0.0)
    R, rl = 0.02, 0.03
    xs = np.arange(-0.3, 1.5, 0.13)
    pegs = np.array([[xx, -(rl + R) + 0.002, R] for xx in xs] +
                    [[xx + 0.06, rl + R - 0.001, R] for xx in xs])
    tw = sm.World(pegs=pegs, c=0.0, mu=0.0, k=2.0e4)
    cw = CWorld(lib, tw)
    x = np.zeros(2 * n + 4)
    x[2 * n + 2] = 0.6
    x[n + 2:2 * n + 2] = [0.3, -0.2, 0.1, 0.2]
    u = np.zeros(n - 1)
    e = np.zeros(1)

    def energy():
        lib.snake_model_contacts(ctypes.byref(p), cw.buf, ptr(x), (CLinkContact * n)(), ptr(e), None)
        return lib.snake_model_kinetic_energy(ctypes.byref(p), ptr(x)) + e[0]

    e0 = energy()
    touched = 0
    for _ in range(100):
        assert lib.snake_integrate_substeps_world(0, ctypes.byref(p), cw.buf, 0.0, ptr(x), ptr(u),
                                                  0.01, 100, ptr(x)) == 0
        touched += e[0] > 0
        assert abs(energy() - e0) / e0 < 1e-3
    assert touched > 10
    assert x[n] > 0.3  # it did slide along the pegs


def test_grid_matches_brute_force_on_a_large_field(lib):
    rng = np.random.default_rng(5)
    n = 10
    pegs = np.column_stack([rng.uniform(-5, 5, 3000), rng.uniform(-5, 5, 3000),
                            rng.uniform(0.02, 0.1, 3000)])
    tw = sm.World(pegs=pegs)
    mdl = sm.Model(sm.Params(n=n))
    p = cparams(lib, n)
    for cell in (0.1, 0.26, 1.0):
        cw = CWorld(lib, tw, cell=cell)
        for _ in range(3):
            x, _u = random_state(rng, n)
            fx, fy, tau = np.zeros(n), np.zeros(n), np.zeros(n)
            lib.snake_model_contact_forces(ctypes.byref(p), cw.buf, ptr(x), ptr(fx), ptr(fy), ptr(tau))
            nfx, nfy, ntau, _ = mdl.contact_forces(x, tw)
            np.testing.assert_allclose(fx, nfx, rtol=1e-9, atol=1e-9)
            np.testing.assert_allclose(tau, ntau, rtol=1e-9, atol=1e-9)


def test_bad_world_refused(lib):
    cp = CContact(0.03, 2e4, 5.0, 0.0, 1e-3)
    buf = ctypes.create_string_buffer(lib.snake_world_sizeof())
    cells = np.zeros(10, dtype=np.intc)
    items = np.zeros(4, dtype=np.intc)
    bad = np.array([[0.0, 0.0, -0.1]])
    assert lib.snake_world_init(buf, ctypes.byref(cp), ptr(bad), 1, None, 0, 0.25,
                                cells.ctypes.data_as(IP), 10, items.ctypes.data_as(IP)) != 0
    nanp = np.array([[np.nan, 0.0, 0.1]])
    assert lib.snake_world_init(buf, ctypes.byref(cp), ptr(nanp), 1, None, 0, 0.25,
                                cells.ctypes.data_as(IP), 10, items.ctypes.data_as(IP)) != 0
    big = np.array([[0.0, 0.0, 0.1], [100.0, 100.0, 0.1]])
    assert lib.snake_world_init(buf, ctypes.byref(cp), ptr(big), 2, None, 0, 0.25,
                                cells.ctypes.data_as(IP), 10, items.ctypes.data_as(IP)) != 0

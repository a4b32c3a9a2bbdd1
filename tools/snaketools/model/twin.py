# SPDX-License-Identifier: MIT
"""snaketools.model.twin - numpy twin of the host simulator's planar snake model.

An independent, vectorised implementation of model (1) (Liljebaeck et al.,
Snake Robots, 2013, ch. 2) and of the ode3 (Bogacki-Shampine) and RK4 fixed
steps, used to cross-check host_sim/model/ and as the speed baseline of
`make bench-model`. It builds K, V, M, W as dense matrices and solves with
numpy.linalg.solve.

Conventions are those of host_sim/model.h: link 1 = tail, link N = head,
phi_i = theta_i - theta_{i+1}, l = HALF link length, state
x = [theta_1..theta_N, px, py, dtheta_1..dtheta_N, dpx, dpy], u = N-1 joint
torques, Coulomb sgn regularised as v / sqrt(v^2 + eps^2) (eps = 0: exact
sgn).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

COULOMB = 0
VISCOUS = 1


@dataclass
class Params:
    n: int = 10
    l: float = 0.1          # half link length (m)
    m: float = 1.0
    J: float | None = None  # default m l^2 / 3
    g: float = 9.81
    friction: int = COULOMB
    mu_t: float = 0.1
    mu_n: float = 1.0
    c_t: float = 0.5
    c_n: float = 3.0
    coulomb_eps: float = 1e-3

    def __post_init__(self):
        if self.J is None:
            self.J = self.m * self.l ** 2 / 3.0
        if not (2 <= self.n):
            raise ValueError("n must be >= 2")
        for name in ("l", "m", "J"):
            v = getattr(self, name)
            if not (np.isfinite(v) and v > 0):
                raise ValueError(f"{name} must be finite and > 0")


class Model:
    """Model (1) for one parameter set; the constant matrices are built once."""

    def __init__(self, p: Params):
        self.p = p
        n = p.n
        self.A = np.eye(n - 1, n) + np.eye(n - 1, n, 1)
        self.D = np.eye(n - 1, n) - np.eye(n - 1, n, 1)
        ddt_inv = np.linalg.inv(self.D @ self.D.T)
        self.K = self.A.T @ ddt_inv @ self.D
        self.V = self.A.T @ ddt_inv @ self.A
        self.e = np.ones(n)

    # -- kinematics --------------------------------------------------------
    def split(self, x):
        n = self.p.n
        return x[:n], x[n:n + 2], x[n + 2:2 * n + 2], x[2 * n + 2:2 * n + 4]

    def positions(self, x):
        th, pp, _, _ = self.split(x)
        l = self.p.l
        return (-l * self.K.T @ np.cos(th) + pp[0], -l * self.K.T @ np.sin(th) + pp[1])

    def velocities(self, x):
        th, _, dth, dp = self.split(x)
        l = self.p.l
        return (l * self.K.T @ (np.sin(th) * dth) + dp[0],
                -l * self.K.T @ (np.cos(th) * dth) + dp[1])

    def joint_angles(self, x):
        th, _, dth, _ = self.split(x)
        return th[:-1] - th[1:], dth[:-1] - dth[1:]

    def heading(self, x):
        return float(np.mean(self.split(x)[0]))

    def kinetic_energy(self, x):
        vx, vy = self.velocities(x)
        dth = self.split(x)[2]
        return 0.5 * self.p.m * float(vx @ vx + vy @ vy) + 0.5 * self.p.J * float(dth @ dth)

    # -- friction ----------------------------------------------------------
    def friction(self, x):
        p = self.p
        th = self.split(x)[0]
        c, s = np.cos(th), np.sin(th)
        vx, vy = self.velocities(x)
        vt = c * vx + s * vy           # along the link
        vn = -s * vx + c * vy          # normal to it
        if p.friction == VISCOUS:
            ft, fn = -p.c_t * vt, -p.c_n * vn
        else:
            if p.coulomb_eps > 0:
                sg = lambda v: v / np.sqrt(v * v + p.coulomb_eps ** 2)  # noqa: E731
            else:
                sg = np.sign
            ft = -p.m * p.g * p.mu_t * sg(vt)
            fn = -p.m * p.g * p.mu_n * sg(vn)
        return c * ft - s * fn, s * ft + c * fn

    # -- obstacles (world.h, docs/obstacles.md) ---------------------------
    def contact_forces(self, x, world):
        """Per-link contact force at the centre (fx, fy) and moment tau, and
        the largest penetration: brute force over every obstacle pair (no
        grid), written independently of host_sim/model/model_contact.c."""
        n, l = self.p.n, self.p.l
        th, _, dth, _ = self.split(x)
        X, Y = self.positions(x)
        VX, VY = self.velocities(x)
        fx, fy, tau = np.zeros(n), np.zeros(n), np.zeros(n)
        depth = 0.0
        for k in range(n):
            t = np.array([np.cos(th[k]), np.sin(th[k])])
            C = np.array([X[k], Y[k]])
            v = np.array([VX[k], VY[k]])
            for sig, q, R in world.pairs(C, t, l):
                F, r, d = world.pair(C, t, v, dth[k], sig, q, R)
                fx[k] += F[0]
                fy[k] += F[1]
                tau[k] += r[0] * F[1] - r[1] * F[0]
                depth = max(depth, d)
        return fx, fy, tau, depth

    # -- dynamics ----------------------------------------------------------
    def rhs_world(self, t, x, u, world):
        """rhs with the contact forces of world added (model-notes section 6)."""
        if world is None:
            return self.rhs(t, x, u)
        cfx, cfy, tau, _ = self.contact_forces(x, world)
        return self.rhs(t, x, u, ext=(cfx, cfy, tau))

    def rhs(self, t, x, u, ext=None):
        p = self.p
        n, l, m, J = p.n, p.l, p.m, p.J
        th, _, dth, dp = self.split(x)
        S, C = np.diag(np.sin(th)), np.diag(np.cos(th))
        ml2 = m * l * l
        M = J * np.eye(n) + ml2 * (S @ self.V @ S + C @ self.V @ C)
        W = ml2 * (S @ self.V @ C - C @ self.V @ S)
        fx, fy = self.friction(x)
        tau = np.zeros(n)
        if ext is not None:
            fx, fy, tau = fx + ext[0], fy + ext[1], ext[2]
        rhs = tau + self.D.T @ u - W @ (dth * dth) + l * S @ self.K @ fx - l * C @ self.K @ fy
        ddth = np.linalg.solve(M, rhs)
        ddp = np.array([self.e @ fx, self.e @ fy]) / (n * m)
        return np.concatenate([dth, dp, ddth, ddp])


@dataclass
class World:
    """Pegs (x, y, r) and walls (x0, y0, x1, y1, r) with the contact law of
    host_sim/model/world.h: capsule links of radius r_link, Hunt-Crossley
    normal force k delta (1 + c ddelta) clipped at 0, Coulomb mu at the
    obstacle regularised by eps, all at the link's surface point."""
    pegs: np.ndarray = None
    walls: np.ndarray = None
    r_link: float = 0.03
    k: float = 2.0e6
    c: float = 5.0
    mu: float = 0.0
    eps: float = 1e-3

    def __post_init__(self):
        self.pegs = np.zeros((0, 3)) if self.pegs is None else np.asarray(self.pegs, float).reshape(-1, 3)
        self.walls = np.zeros((0, 5)) if self.walls is None else np.asarray(self.walls, float).reshape(-1, 5)

    def pairs(self, C, t, l):
        """(sig, q, R) of every contact candidate of the link (C, t, l)."""
        out = []
        clamp = lambda v: min(max(v, -l), l)  # noqa: E731
        for x, y, r in self.pegs:
            q = np.array([x, y])
            out.append((clamp(float((q - C) @ t)), q, r))
        for x0, y0, x1, y1, r in self.walls:
            a, b = np.array([x0, y0]), np.array([x1, y1])
            e = b - a
            for end in (-1.0, 1.0):
                P = C + end * l * t
                u = float((P - a) @ e / (e @ e)) if e @ e > 0 else 0.0
                out.append((end * l, a + min(max(u, 0.0), 1.0) * e, r))
            for q in (a, b):
                sg = float((q - C) @ t)
                if -l < sg < l:
                    out.append((sg, q, r))
        return out

    def pair(self, C, t, v, om, sig, q, R):
        """Force F (global), arm r (centre to the surface point), penetration."""
        P = C + sig * t
        w = P - q
        d = float(np.hypot(*w))
        if d >= self.r_link + R:
            return np.zeros(2), np.zeros(2), 0.0
        nrm = w / d if d > 1e-12 else np.array([-t[1], t[0]])
        delta = self.r_link + R - d
        r = sig * t - self.r_link * nrm
        vc = v + om * np.array([-r[1], r[0]])
        vn = float(vc @ nrm)
        fn = max(0.0, self.k * delta * (1.0 + self.c * (-vn)))
        F = fn * nrm
        if self.mu > 0 and fn > 0:
            vt = vc - vn * nrm
            F = F - self.mu * fn * vt / np.sqrt(vt @ vt + self.eps ** 2)
        return F, r, delta


# -- fixed-step integrators ------------------------------------------------
def step_ode3(f, t, x, u, h):
    """Bogacki-Shampine 3rd order (Matlab ode3), u held over the step."""
    k1 = f(t, x, u)
    k2 = f(t + h / 2, x + (h / 2) * k1, u)
    k3 = f(t + 3 * h / 4, x + (3 * h / 4) * k2, u)
    return x + h * (2 * k1 + 3 * k2 + 4 * k3) / 9


def step_rk4(f, t, x, u, h):
    """Classic Runge-Kutta 4, u held over the step."""
    k1 = f(t, x, u)
    k2 = f(t + h / 2, x + (h / 2) * k1, u)
    k3 = f(t + h / 2, x + (h / 2) * k2, u)
    k4 = f(t + h, x + h * k3, u)
    return x + (h / 6) * (k1 + 2 * k2 + 2 * k3 + k4)


STEPPERS = {"ode3": step_ode3, "rk4": step_rk4}


# -- the stand-in controller of bench/model/model_demo.c -----------------------
def serpenoid_pd(x, t, n, alpha=np.radians(30), omega=np.radians(70),
                 delta=np.radians(40), offset=0.0, kp=20.0, kd=0.15):
    j = np.arange(n - 1)
    ref = alpha * np.sin(omega * t + j * delta) + offset
    th, dth = x[:n], x[n + 2:2 * n + 2]
    return kp * (ref - (th[:-1] - th[1:])) - kd * (dth[:-1] - dth[1:])


def run(model: Model, t_end, dt=0.01, substeps=1, method="ode3", **ctrl):
    """Closed-loop run from the straight pose at rest; returns the final state."""
    n = model.p.n
    x = np.zeros(2 * n + 4)
    step = STEPPERS[method]
    periods = int(round(t_end / dt))
    hs = dt / substeps
    for i in range(periods):
        t = i * dt
        u = serpenoid_pd(x, t, n, **ctrl)
        for k in range(substeps):
            x = step(model.rhs, t + k * hs, x, u, hs)
    return x


if __name__ == "__main__":
    mdl = Model(Params(n=10))
    xf = run(mdl, 2.0)
    print(f"N=10, 2 s of serpenoid + PD at 0.01 s: CM moved to ({xf[10]:.4f}, {xf[11]:.4f}) m")

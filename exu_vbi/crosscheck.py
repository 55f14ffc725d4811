"""An independent SciPy solution of the paper's classical model, for tests and benchmarks only.

This is *not* the engine behind exu_vbi's results (that is Exudyn); it is a second, plain
implementation written straight from the paper's equations - Eq. (9) for the vehicle,
Eq. (10) for the contact forces, Eq. (1) for the two-span 2-DOF bridge with
k11 = k22 = 1536*23 EI/(448 l^3), k12 = 1536*9 EI/(448 l^3) - integrated by
``scipy.integrate.solve_ivp``. It shares no code with the Exudyn model except the parameter
dataclasses. Needs SciPy (the ``test`` extra).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from .params import BridgeParams, Tatra815, VehicleState
from .road import RoadProfile, SmoothRoad


@dataclass
class ReferenceSolution:
    """Time (T,) s and states: r (T, 5) vehicle r1..r5, v (T, 2) mid-span deflections, m."""

    t: np.ndarray
    r: np.ndarray
    v: np.ndarray
    nfev: int


def solve_classical_scipy(*, bridge: BridgeParams, vehicle: Tatra815, state: VehicleState,
                          speed_kmh: float, t_end: float, t_eval: np.ndarray | None = None,
                          load_distribution: str = "sine", road: RoadProfile | None = None,
                          rtol: float = 1e-6, atol: float = 1e-10, method: str = "RK45",
                          x0: float = 0.0, bridge_on: bool = True) -> ReferenceSolution:
    """Solve Eqs. (1), (9), (10) for two equal spans with SciPy.

    ``bridge_on=False`` puts the vehicle on a rigid road (u = road only).
    """
    from scipy.integrate import solve_ivp

    if len(bridge.spans) != 2 or bridge.spans[0] != bridge.spans[1]:
        raise ValueError("the SciPy cross-check covers two equal spans only")
    road = road or SmoothRoad()
    p = vehicle
    l = bridge.spans[0]  # noqa: E741
    EI = bridge.E * bridge.I
    kf = 1536.0 * EI / (448.0 * l**3)
    k11, k12 = 23.0 * kf, 9.0 * kf
    mb = bridge.mu * l / 2.0
    cb = mb * 2.0 * bridge.omega_b
    e = speed_kmh / 3.6
    s = p.a + p.b
    G6 = p.g * (p.m1 * p.b / s + p.m2)
    G7 = 0.5 * p.g * (p.m1 * p.a / s + p.m3)
    offs = (0.0, s - p.c, s + p.c)
    k1, k2, k3, k4, k5 = p.k1, p.k2, p.k3, p.k4, p.k5
    b1, b2, b3, b4, b5 = p.b1, p.b2, p.b3, p.b4, p.b5
    a, b, c = p.a, p.b, p.c
    sine = load_distribution == "sine"
    smooth = isinstance(road, SmoothRoad)
    pi_l = math.pi / l

    def under(x: float, v1: float, v2: float, v1d: float, v2d: float) -> tuple[float, ...]:
        """u, u_dot under a wheel at x, and the span index with its load weight."""
        if bridge_on and 0.0 <= x < 2 * l:
            j = 0 if x < l else 1
            xi = x - j * l
            phi = math.sin(pi_l * xi)
            dphi = pi_l * math.cos(pi_l * xi)
            vj, vjd = (v1, v1d) if j == 0 else (v2, v2d)
            u, ud = phi * vj, phi * vjd + e * dphi * vj
            if sine:
                wf = phi
            else:
                wf = 2 * xi / l if xi <= 0.5 * l else 2 * (l - xi) / l
        else:
            j, u, ud, wf = -1, 0.0, 0.0, 0.0
        if not smooth:
            u += float(road.elevation(np.array(x)))
            ud += e * float(road.slope(np.array(x)))
        return u, ud, j, wf

    def rhs(t: float, y: np.ndarray) -> np.ndarray:
        r1, r2, r3, r4, r5, v1, v2, r1d, r2d, r3d, r4d, r5d, v1d, v2d = y
        xf = x0 + e * t
        u3, u3d, j3, w3 = under(xf - offs[0], v1, v2, v1d, v2d)
        u4, u4d, j4, w4 = under(xf - offs[1], v1, v2, v1d, v2d)
        u5, u5d, j5, w5 = under(xf - offs[2], v1, v2, v1d, v2d)
        d1 = r1 - a * r2 - r3
        d1d = r1d - a * r2d - r3d
        d2 = r1 + b * r2 - r4
        d2d = r1d + b * r2d - r4d
        t3 = k3 * (r3 - u3) + b3 * (r3d - u3d)
        t4 = k4 * (r4 - c * r5 - u4) + b4 * (r4d - c * r5d - u4d)
        t5 = k5 * (r4 + c * r5 - u5) + b5 * (r4d + c * r5d - u5d)
        s1 = k1 * d1 + b1 * d1d
        s2 = k2 * d2 + b2 * d2d
        # Eq. (9), f2 = 0
        r1dd = -(s1 + s2) / p.m1
        r2dd = -(-a * s1 + b * s2) / p.I_y1
        r3dd = -(-s1 + t3) / p.m2
        r4dd = -(-s2 + t4 + t5) / p.m3
        r5dd = -(-c * t4 + c * t5) / p.I_y3
        # Eq. (10): F_int = -G + tyre force; Eq. (7): F_j = sum Phi_F F_int
        F = [0.0, 0.0]
        for jj, wf, Fint in ((j3, w3, -G6 + t3), (j4, w4, -G7 + t4), (j5, w5, -G7 + t5)):
            if jj >= 0:
                F[int(jj)] += wf * Fint
        v1dd = (F[0] - cb * v1d - k11 * v1 - k12 * v2) / mb
        v2dd = (F[1] - cb * v2d - k12 * v1 - k11 * v2) / mb
        return np.array([r1d, r2d, r3d, r4d, r5d, v1d, v2d,
                         r1dd, r2dd, r3dd, r4dd, r5dd, v1dd, v2dd])

    y0 = np.array(list(state.r) + [0.0, 0.0] + list(state.r_dot) + [0.0, 0.0])
    kw: dict[str, Any] = {"rtol": rtol, "atol": atol, "method": method}
    if t_eval is not None:
        kw["t_eval"] = t_eval
    sol = solve_ivp(rhs, (0.0, t_end), y0, **kw)
    if not sol.success:
        raise RuntimeError(f"solve_ivp failed: {sol.message}")
    return ReferenceSolution(t=sol.t, r=sol.y[0:5].T, v=sol.y[5:7].T, nfev=int(sol.nfev))


@dataclass
class ModalReferenceSolution:
    """Time (T,) s, vehicle r (T, 5), mid-span deflections w (T, n_spans) in m."""

    t: np.ndarray
    r: np.ndarray
    w: np.ndarray
    nfev: int


def solve_modal_scipy(*, bridge: BridgeParams, vehicle: Tatra815, state: VehicleState,
                      speed_kmh: float, t_end: float, t_eval: np.ndarray | None = None,
                      n_modes: int = 12, elements_per_span: int = 20, rtol: float = 1e-6,
                      atol: float = 1e-10, method: str = "RK45") -> ModalReferenceSolution:
    """The FEM bridge reduced to ``n_modes`` modes, with Eq. (9)-(10), by ``solve_ivp``.

    The beam's mass and stiffness come from :mod:`exu_vbi.beam` (parameter derivation only);
    the modal coupling at the wheels uses the Hermite shape functions written out here.
    Damping 2 omega_b per mode, as in exu_vbi's FEM model.
    """
    from scipy.integrate import solve_ivp

    from .beam import hermite_shape, mesh_beam

    mesh = mesh_beam(bridge, elements_per_span)
    Kf, Mf = mesh.K_free, mesh.M_free
    Lc = np.linalg.cholesky(Mf)
    Li = np.linalg.inv(Lc)
    lam, Y = np.linalg.eigh(Li @ Kf @ Li.T)
    Phi_free = Li.T @ Y[:, :n_modes]
    Phi = np.zeros((mesh.n_dof, n_modes))
    Phi[mesh.free] = Phi_free
    om2 = lam[:n_modes]
    xs = mesh.x
    L_total = xs[-1]

    def modal_rows(x: float) -> tuple[np.ndarray, np.ndarray]:
        """Mode shapes and slopes at x (zeros off the bridge)."""
        if not (0.0 <= x <= L_total):
            return np.zeros(n_modes), np.zeros(n_modes)
        e = min(max(int(np.searchsorted(xs, x, side="right")) - 1, 0), len(xs) - 2)
        Le = xs[e + 1] - xs[e]
        N, dN = hermite_shape(np.array((x - xs[e]) / Le), np.array(Le))
        dofs = [2 * e, 2 * e + 1, 2 * e + 2, 2 * e + 3]
        return N @ Phi[dofs], dN @ Phi[dofs]

    p = vehicle
    e_sp = speed_kmh / 3.6
    s = p.a + p.b
    G = (p.g * (p.m1 * p.b / s + p.m2), 0.5 * p.g * (p.m1 * p.a / s + p.m3),
         0.5 * p.g * (p.m1 * p.a / s + p.m3))
    offs = (0.0, s - p.c, s + p.c)
    kt, bt = (p.k3, p.k4, p.k5), (p.b3, p.b4, p.b5)
    cb = 2.0 * bridge.omega_b
    nm = n_modes

    def rhs(t: float, y: np.ndarray) -> np.ndarray:
        r, rd = y[0:5], y[5 + nm:10 + nm]
        q, qd = y[5:5 + nm], y[10 + nm:]
        r1, r2, r3, r4, r5 = r
        r1d, r2d, r3d, r4d, r5d = rd
        wheel = (r3, r4 - p.c * r5, r4 + p.c * r5)
        wheel_d = (r3d, r4d - p.c * r5d, r4d + p.c * r5d)
        Fq = np.zeros(nm)
        T = []
        for i in range(3):
            phi, dphi = modal_rows(e_sp * t - offs[i])
            u, ud = phi @ q, phi @ qd + e_sp * (dphi @ q)
            Ti = kt[i] * (wheel[i] - u) + bt[i] * (wheel_d[i] - ud)  # Eq. (10) without -G
            T.append(Ti)
            Fq += phi * (-G[i] + Ti)
        s1 = p.k1 * (r1 - p.a * r2 - r3) + p.b1 * (r1d - p.a * r2d - r3d)
        s2 = p.k2 * (r1 + p.b * r2 - r4) + p.b2 * (r1d + p.b * r2d - r4d)
        rdd = np.array([-(s1 + s2) / p.m1, -(-p.a * s1 + p.b * s2) / p.I_y1,
                        -(-s1 + T[0]) / p.m2, -(-s2 + T[1] + T[2]) / p.m3,
                        -(-p.c * T[1] + p.c * T[2]) / p.I_y3])
        qdd = Fq - cb * qd - om2 * q
        return np.concatenate([rd, qd, rdd, qdd])

    y0 = np.concatenate([state.r, np.zeros(nm), state.r_dot, np.zeros(nm)])
    kw: dict[str, Any] = {"rtol": rtol, "atol": atol, "method": method}
    if t_eval is not None:
        kw["t_eval"] = t_eval
    sol = solve_ivp(rhs, (0.0, t_end), y0, **kw)
    if not sol.success:
        raise RuntimeError(f"solve_ivp failed: {sol.message}")
    mids = np.array(bridge.midspans)
    rows = np.array([modal_rows(x)[0] for x in mids])  # (n_spans, n_modes)
    w = sol.y[5:5 + nm].T @ rows.T
    return ModalReferenceSolution(t=sol.t, r=sol.y[0:5].T, w=w, nfev=int(sol.nfev))

"""The moving wheel-bridge contact: tyre forces placed on the bridge as the vehicle moves.

Each wheel i at x_i(t) = x0 - offset_i + e t has a tyre (stiffness k_i, damping c_i,
static load G_i) between its axle and the road. With the bridge shape weights at x_i
(see :mod:`exu_vbi.shapes`) the tyre compression and its total time derivative are

    delta_i   = w_i . q_b - L_i . q_v + r(x_i)
    delta_i'  = w_i . q_b' + e wx_i . q_b - L_i . q_v' + e r'(x_i)     (convective term e wx)

(L_i picks the wheel's vertical displacement from the vehicle coordinates, r is the road
unevenness), the compressive tyre force is F_i = G_i + k_i delta_i + c_i delta_i' and its
generalized force is +L_i F_i on the vehicle and -wf_i F_i on the bridge (Eq. 7; wf is the
load distribution Phi_F). The paper's contact force (Eq. 10, up positive) is F_int = -F_i.

A moving mass m riding rigidly on the surface (no tyre) adds its inertia: it loads the
bridge with -wf m u'' where u'' = w.q_b'' + 2 e wx.q_b' + e^2 wxx.q_b (+ e^2 r''), i.e. a
coupling mass matrix m wf w^T and the convective terms.

The coupling is linear in the coordinates with coefficients that depend on time only:
M_c(t) q'' + K_c(t) q + D_c(t) q' = f_c(t). It lives in one Exudyn ``ObjectGenericODE2``
over the bridge and wheel-carrying vehicle nodes, in one of two ways:

- ``ltv`` (implicit solvers): a pre-step function writes K_c, D_c, f_c at the *end* of the
  coming step, where generalized-alpha/Newmark evaluate the residual, so every Newton
  iterate sees the exact contact forces of its own state; no Python runs inside Newton.
  The matrices are tabulated in vectorised chunks of steps ahead of time.
- ``force`` (explicit solvers): a force user function evaluates the same terms at every
  stage time and state.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from .road import RoadProfile, SmoothRoad
from .shapes import BridgeShape


@dataclass(frozen=True)
class Wheels:
    """The tyres of a vehicle.

    Attributes
    ----------
    names : (W,) labels; offset : (W,) m behind the vehicle reference point (front axle);
    k : (W,) N/m; c : (W,) N s/m; G : (W,) N, static wheel loads (compression positive);
    vidx : (W, Q) indices into the vehicle coupling coordinates; vw : (W, Q) weights, so that
    the wheel's vertical displacement is sum(vw * q_v[vidx]);
    m : (W,) kg, a mass riding rigidly on the surface at the wheel (a moving mass), or None.
    """

    names: tuple[str, ...]
    offset: np.ndarray
    k: np.ndarray
    c: np.ndarray
    G: np.ndarray
    vidx: np.ndarray
    vw: np.ndarray
    m: np.ndarray | None = None

    @property
    def count(self) -> int:
        """Number of wheels W."""
        return len(self.names)

    @property
    def has_mass(self) -> bool:
        """True if a wheel carries a rigidly riding mass."""
        return self.m is not None and bool(np.any(self.m > 0))


class MovingContact:
    """Tyre forces of a set of wheels moving at constant speed over a bridge shape."""

    def __init__(self, shape: BridgeShape, wheels: Wheels, n_vehicle_coords: int,
                 speed: float, x0: float, road: RoadProfile) -> None:
        self.shape = shape
        self.wheels = wheels
        self.nb = int(shape.n_coords)
        self.nv = int(n_vehicle_coords)
        self.nc = self.nb + self.nv
        self.speed = float(speed)
        self.x0 = float(x0)
        self.road = road

    # -- geometry ------------------------------------------------------------------------
    def positions(self, t: np.ndarray) -> np.ndarray:
        """Wheel positions x_i(t) in m, shape (T, W)."""
        t = np.atleast_1d(np.asarray(t, dtype=float))
        return self.x0 - self.wheels.offset[None, :] + self.speed * t[:, None]

    def _pieces(self, t: np.ndarray) -> tuple[np.ndarray, ...]:
        """Index set J and vectors B (force distribution), colK, colD over J; load f0.

        Shapes (T, W, E) with E = P + Q, and f0 (T, W).
        """
        wh = self.wheels
        X = self.positions(t)
        T, W = X.shape
        bidx, w, wx, wf = self.shape.weights(X)
        e = self.speed
        vidx = np.broadcast_to(wh.vidx[None] + self.nb, (T,) + wh.vidx.shape)
        vw = np.broadcast_to(wh.vw[None], (T,) + wh.vw.shape)
        k = wh.k[None, :, None]
        c = wh.c[None, :, None]
        J = np.concatenate([bidx, vidx], axis=-1)
        B = np.concatenate([-wf, vw], axis=-1)
        colK = np.concatenate([k * w + c * e * wx, -k * vw], axis=-1)
        colD = np.concatenate([c * w, -c * vw], axis=-1)
        f0 = wh.G[None, :] + wh.k[None, :] * self.road.elevation(X) \
            + wh.c[None, :] * e * self.road.slope(X)
        return J, B, colK, colD, f0

    def _mass_pieces(self, t: np.ndarray) -> tuple[np.ndarray, ...]:
        """Bridge indices (T, W, P), rows m*wf and columns w, 2 e wx, e^2 wxx; and -e^2 r''.

        The generalized force on the bridge is -(m wf) u'' with u'' = w.q'' + 2 e wx.q'
        + e^2 wxx.q + e^2 r'' (shapes (T, W, P) and (T, W)).
        """
        wh = self.wheels
        X = self.positions(t)
        bidx, w, wx, wf = self.shape.weights(X)
        wxx = self.shape.curvature(X)
        m = wh.m[None, :, None]  # type: ignore[index]
        e = self.speed
        fm = -e * e * self.road.curvature(X)
        return bidx, m * wf, w, 2.0 * e * wx, e * e * wxx, fm

    # -- coupling matrices -----------------------------------------------------------------
    def dense(self, t: np.ndarray) -> tuple[np.ndarray, ...]:
        """K_c, D_c (T, nc, nc), f_c (T, nc) at times t, and M_c (T, nc, nc) with masses."""
        J, B, colK, colD, f0 = self._pieces(t)
        T, W, _ = J.shape
        nc = self.nc

        def scatter(idx: np.ndarray, vals: np.ndarray) -> np.ndarray:
            # per wheel a dense vector over the coupling coordinates: (T, W, nc); an index
            # may repeat (zero-weight padding), so the values are summed
            flat = ((np.arange(T)[:, None, None] * W + np.arange(W)[None, :, None]) * nc
                    + idx).ravel()
            return np.bincount(flat, vals.ravel(), minlength=T * W * nc).reshape(T, W, nc)

        BdT = scatter(J, B).transpose(0, 2, 1)
        K = -np.matmul(BdT, scatter(J, colK))
        D = -np.matmul(BdT, scatter(J, colD))
        f = np.matmul(BdT, f0[..., None])[..., 0]
        if not self.wheels.has_mass:
            return K, D, f
        Jb, Bm, cM, cD, cK, fm = self._mass_pieces(t)
        BmT = scatter(Jb, Bm).transpose(0, 2, 1)
        M = np.matmul(BmT, scatter(Jb, cM))
        D += np.matmul(BmT, scatter(Jb, cD))
        K += np.matmul(BmT, scatter(Jb, cK))
        f += np.matmul(BmT, fm[..., None])[..., 0]
        return K, D, f, M

    def triplets(self, t: np.ndarray) -> tuple[np.ndarray, ...]:
        """Sparse K_c, D_c (and M_c with masses) as (T, E2, 3) arrays of (row, col, value).

        f_c comes dense (T, nc). Entries may repeat an index (Exudyn sums them) or be zero.
        """
        J, B, colK, colD, f0 = self._pieces(t)
        T = J.shape[0]

        def outer(idx: np.ndarray, rows_v: np.ndarray, cols_v: np.ndarray) -> np.ndarray:
            E = idx.shape[-1]
            shp = idx.shape[:2] + (E, E)
            r = np.broadcast_to(idx[..., :, None], shp).reshape(T, -1)
            c = np.broadcast_to(idx[..., None, :], shp).reshape(T, -1)
            v = (rows_v[..., :, None] * cols_v[..., None, :]).reshape(T, -1)
            return np.stack([r, c, v], axis=-1).astype(float)

        Kt, Dt = outer(J, -B, colK), outer(J, -B, colD)
        f = np.zeros((T, self.nc))
        ti = np.broadcast_to(np.arange(T)[:, None, None], J.shape)
        np.add.at(f, (ti, J), B * f0[..., None])
        if not self.wheels.has_mass:
            return Kt, Dt, f
        Jb, Bm, cM, cD, cK, fm = self._mass_pieces(t)
        Mt = outer(Jb, Bm, cM)
        Kt = np.concatenate([Kt, outer(Jb, Bm, cK)], axis=1)
        Dt = np.concatenate([Dt, outer(Jb, Bm, cD)], axis=1)
        np.add.at(f, (np.broadcast_to(np.arange(T)[:, None, None], Jb.shape), Jb),
                  Bm * fm[..., None])
        return Kt, Dt, f, Mt

    # -- tyre forces from a recorded state --------------------------------------------------
    def compression(self, t: np.ndarray, qb: np.ndarray, qb_t: np.ndarray, qv: np.ndarray,
                    qv_t: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Tyre compression delta (m) and its rate (m/s), shapes (T, W).

        ``qb`` (T, nb), ``qv`` (T, nv) are the coupling coordinates of bridge and vehicle.
        """
        wh = self.wheels
        X = self.positions(t)
        bidx, w, wx, _ = self.shape.weights(X)
        T = X.shape[0]
        ti = np.arange(T)[:, None, None]
        qbw, qbw_t = qb[ti, bidx], qb_t[ti, bidx]
        qvw, qvw_t = qv[ti, wh.vidx[None]], qv_t[ti, wh.vidx[None]]
        r, rx = self.road.elevation(X), self.road.slope(X)
        delta = np.sum(w * qbw, -1) - np.sum(wh.vw[None] * qvw, -1) + r
        delta_t = (np.sum(w * qbw_t, -1) + self.speed * np.sum(wx * qbw, -1)
                   - np.sum(wh.vw[None] * qvw_t, -1) + self.speed * rx)
        return delta, delta_t

    def tyre_forces(self, t: np.ndarray, qb: np.ndarray, qb_t: np.ndarray, qv: np.ndarray,
                    qv_t: np.ndarray) -> np.ndarray:
        """Compressive tyre forces G + k delta + c delta' in N, shape (T, W).

        A rigidly riding mass adds m u'', with u the surface under it differentiated twice
        along the record (central differences: second order in the output step).
        """
        d, d_t = self.compression(t, qb, qb_t, qv, qv_t)
        wh = self.wheels
        F = wh.G[None] + wh.k[None] * d + wh.c[None] * d_t
        if wh.has_mass and len(t) > 2:
            X = self.positions(t)
            bidx, w, _, _ = self.shape.weights(X)
            u = np.sum(w * qb[np.arange(len(t))[:, None, None], bidx], -1) \
                + self.road.elevation(X)
            u_t = np.gradient(u, t, axis=0)
            F = F + wh.m[None] * np.gradient(u_t, t, axis=0)  # type: ignore[index]
        return F


# -----------------------------------------------------------------------------------------
# Exudyn side
# -----------------------------------------------------------------------------------------
SPARSE_ABOVE = 40  # coupling coordinates; above this the matrices go to Exudyn as triplets


class _StepTable:
    """The coupling matrices on the step grid t_n = n*h, in chunks computed on demand.

    An entry is (K_c, D_c, f_c) or, with a moving mass, (K_c, D_c, f_c, M_c): dense
    (nc, nc) matrices, or (E2, 3) triplets for large couplings, which are handed to Exudyn
    through reused ``MatrixContainer`` objects.
    """

    def __init__(self, contact: MovingContact, h: float, sparse: bool, chunk: int = 512) -> None:
        self.contact = contact
        self.h = h
        self.sparse = sparse
        self.chunk = chunk
        self.start = -1
        self.data: tuple[np.ndarray, ...] = ()

    def compute(self, t: np.ndarray) -> tuple[np.ndarray, ...]:
        """Matrices (dense or triplets) at the times t."""
        return self.contact.triplets(t) if self.sparse else self.contact.dense(t)

    def fill(self, n: int) -> None:
        """Tabulate steps n ... n + chunk - 1."""
        self.start = n
        self.data = self.compute(self.h * np.arange(n, n + self.chunk))

    def at(self, t: float) -> tuple[np.ndarray, ...]:
        """The matrices at time t (tabulated on the grid, computed directly off it)."""
        n_float = t / self.h
        n = int(round(n_float))
        if abs(n_float - n) > 1e-6:  # off the grid (a reduced step): compute directly
            return tuple(a[0] for a in self.compute(np.array([t])))
        if not (0 <= n - self.start < self.chunk) or self.start < 0:
            self.fill(n)
        i = n - self.start
        return tuple(a[i] for a in self.data)


@dataclass
class ContactHandle:
    """The coupling object in an Exudyn system (returned by :func:`attach_contact`)."""

    object_index: Any
    mode: str
    sparse: bool
    table: _StepTable

    def set_at(self, mbs: Any, t: float) -> None:
        """Write the coupling matrices at time t into the object (static solves).

        Computed afresh (not from the table), so a changed ``contact.x0`` takes effect.
        """
        mats = tuple(a[0] for a in self.table.compute(np.array([t])))
        _Writer(mbs, self.object_index, self.sparse, self.table.contact.nc)(*mats)


class _Writer:
    """Writes K_c, D_c, f_c (and M_c) into the coupling object."""

    def __init__(self, mbs: Any, oC: Any, sparse: bool, nc: int) -> None:
        import exudyn as exu

        self.set = mbs.SetObjectParameter
        self.oC = oC
        self.sparse = sparse
        self.nc = nc
        self.mc = [exu.MatrixContainer() for _ in range(3)] if sparse else []

    def __call__(self, K: Any, D: Any, f: np.ndarray, M: Any = None) -> None:
        set_, oC = self.set, self.oC
        if self.sparse:
            nc = self.nc
            self.mc[0].SetWithSparseMatrix(K, nc, nc)
            self.mc[1].SetWithSparseMatrix(D, nc, nc)
            K, D = self.mc[0], self.mc[1]
            if M is not None:
                self.mc[2].SetWithSparseMatrix(M, nc, nc)
                M = self.mc[2]
        set_(oC, "stiffnessMatrix", K)
        set_(oC, "dampingMatrix", D)
        set_(oC, "forceVector", f)
        if M is not None:
            set_(oC, "massMatrix", M)


def _matrix(A: np.ndarray | None, sparse: bool, nc: int) -> Any:
    """Initial matrix for the object: dense array or MatrixContainer of triplets."""
    import exudyn as exu

    if not sparse:
        return np.zeros((nc, nc)) if A is None else A
    m = exu.MatrixContainer()
    m.SetWithSparseMatrix(np.zeros((0, 3)) if A is None else A, nc, nc)
    return m


def attach_contact(mbs: Any, contact: MovingContact, nodes: list[Any], *, mode: str,
                   step: float) -> ContactHandle:
    """Add the coupling ``ObjectGenericODE2`` over ``nodes`` (bridge first, then vehicle).

    Parameters
    ----------
    mode
        ``'ltv'`` for implicit solvers, ``'force'`` for explicit ones, ``'static'`` for a
        frozen contact (static solves; the speed is irrelevant there).
    step
        Integration step in s (the grid of the ``ltv`` table).
    """
    from exudyn.itemInterface import ObjectGenericODE2

    if mode not in ("ltv", "force", "static"):
        raise ValueError(f"contact mode must be one of 'ltv', 'force', 'static' (got {mode!r})")
    nc = contact.nc
    sparse = nc > SPARSE_ABOVE
    table = _StepTable(contact, step, sparse)
    if mode == "force":
        if contact.wheels.has_mass:
            raise ValueError("solver: a moving mass needs an implicit solver "
                             "('generalized_alpha' or 'newmark')")
        oC = mbs.AddObject(ObjectGenericODE2(nodeNumbers=nodes,
                                             massMatrix=_matrix(None, sparse, nc),
                                             forceUserFunction=stage_force(contact)))
        return ContactHandle(oC, mode, sparse, table)

    first = table.at(0.0)
    K0, D0, f0 = first[:3]
    M0 = first[3] if len(first) > 3 else None
    oC = mbs.AddObject(ObjectGenericODE2(nodeNumbers=nodes, massMatrix=_matrix(M0, sparse, nc),
                                         stiffnessMatrix=_matrix(K0, sparse, nc),
                                         dampingMatrix=_matrix(D0, sparse, nc),
                                         forceVector=f0))
    handle = ContactHandle(oC, mode, sparse, table)
    if mode == "static":
        return handle

    write = _Writer(mbs, oC, sparse, nc)
    set_param = mbs.SetObjectParameter
    inv_h = 1.0 / step
    plain = not sparse and not contact.wheels.has_mass

    def pre_step(mbs_: Any, t: float) -> bool:
        # Exudyn calls this with t = end of the coming step, where the implicit solvers
        # evaluate the residual. Hot path inlined: it runs once a step and is most of a
        # classical run's cost (see benchmarks/bench_single_run.py).
        nf = t * inv_h
        i = int(nf + 0.5) - table.start
        if 0 <= i < table.chunk and table.start >= 0 and abs(nf - int(nf + 0.5)) < 1e-6:
            if plain:
                K, D, f = table.data
                set_param(oC, "stiffnessMatrix", K[i])
                set_param(oC, "dampingMatrix", D[i])
                set_param(oC, "forceVector", f[i])
            else:
                write(*(a[i] for a in table.data))
        else:
            write(*table.at(t))
        return True

    mbs.SetPreStepUserFunction(pre_step)
    return handle


def stage_force(contact: MovingContact) -> Any:
    """The coupling's generalized force as an Exudyn force user function, in plain Python.

    Called by the explicit solvers at every stage with that stage's time and state; it
    evaluates the same tyre law as :meth:`MovingContact.dense` one wheel at a time, without
    NumPy, because a Python call per stage is this path's whole cost (about 4 us).
    """
    wh = contact.wheels
    nc, nb, e, x0 = contact.nc, contact.nb, contact.speed, contact.x0
    point = contact.shape.point
    road = contact.road
    smooth = isinstance(road, SmoothRoad)
    wheels = []
    for k in range(wh.count):
        vid = [(nb + int(i), float(w)) for i, w in zip(wh.vidx[k], wh.vw[k]) if w != 0.0]
        wheels.append((x0 - float(wh.offset[k]), float(wh.k[k]), float(wh.c[k]),
                       float(wh.G[k]), vid))

    def force(mbs: Any, t: float, item: int, q: list[float], q_t: list[float]) -> list[float]:
        out = [0.0] * nc
        for xs, k, c, G, vid in wheels:
            x = xs + e * t
            pts = point(x)
            u = ud = 0.0
            for i, w, wx, _ in pts:
                u += w * q[i]
                ud += w * q_t[i] + e * wx * q[i]
            if not smooth:
                xa = np.array(x)
                u += float(road.elevation(xa))
                ud += e * float(road.slope(xa))
            for i, w in vid:
                u -= w * q[i]
                ud -= w * q_t[i]
            F = G + k * u + c * ud
            for i, _, _, wf in pts:
                out[i] -= wf * F
            for i, w in vid:
                out[i] += w * F
        return out

    return force

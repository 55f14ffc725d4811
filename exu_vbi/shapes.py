"""Where a point of the bridge sits in the bridge's coordinates: the moving-contact geometry.

A *shape* maps positions x along the bridge to the bridge coordinates that carry the
deflection there. For points X of any shape (...), :meth:`weights` returns

- ``idx`` (..., P): indices into the bridge coordinate vector q_b,
- ``w`` (..., P): deflection weights, w(x) = sum(w * q_b[idx]),
- ``wx`` (..., P): slope weights, dw/dx(x) = sum(wx * q_b[idx]) (the convective term),
- ``wf`` (..., P): load weights, the generalized force of a unit upward force at x.

All weights are zero off the bridge (the rigid approach and run-off). :meth:`point` gives
the same for one scalar position as a list of (idx, w, wx, wf) tuples (empty off the
bridge), in plain Python: it is what the explicit solvers call at every stage.
"""

from __future__ import annotations

import bisect
import math
from typing import Protocol

import numpy as np

from .beam import BeamMesh
from .params import BridgeParams


class BridgeShape(Protocol):
    """Interface shared by every bridge model's contact geometry."""

    n_coords: int
    length: float

    def weights(self, X: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """Return (idx, w, wx, wf) at positions X, see the module docstring."""
        ...

    def point(self, x: float) -> list[tuple[int, float, float, float]]:
        """Return [(idx, w, wx, wf), ...] at one position x (empty off the bridge)."""
        ...

    def curvature(self, X: np.ndarray) -> np.ndarray:
        """Weights wxx (..., P) of d^2w/dx^2 on the same ``idx`` as :meth:`weights`."""
        ...


def _span_of(bridge: BridgeParams, X: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Span index (clipped), local coordinate and on-bridge mask; spans are half-open."""
    sup = np.asarray(bridge.supports)
    j = np.clip(np.searchsorted(sup, X, side="right") - 1, 0, len(bridge.spans) - 1)
    on = (X >= 0.0) & (X < sup[-1])
    return j, X - sup[j], on


def sine_load(xi: np.ndarray, l: np.ndarray) -> np.ndarray:  # noqa: E741
    """Load distribution Phi_F = sin(pi x / l) (consistent with Phi_v; reproduces Table 1)."""
    return np.sin(np.pi * xi / l)


def linear_load(xi: np.ndarray, l: np.ndarray) -> np.ndarray:  # noqa: E741
    """Load distribution Phi_F of Eq. (2): the hat function 2x/l, 2(l - x)/l."""
    return np.where(xi <= 0.5 * l, 2.0 * xi / l, 2.0 * (l - xi) / l)


LOAD_DISTRIBUTION_FUNCTIONS = {"sine": sine_load, "linear": linear_load}


class ClassicalShape:
    """One sine DOF per span (§2.1): w(x) = sin(pi (x - x_j)/l_j) v_j on span j (Eq. 3-4)."""

    def __init__(self, bridge: BridgeParams, load_distribution: str = "sine") -> None:
        if load_distribution not in LOAD_DISTRIBUTION_FUNCTIONS:
            raise ValueError("load_distribution must be one of "
                             f"{', '.join(map(repr, LOAD_DISTRIBUTION_FUNCTIONS))} "
                             f"(got {load_distribution!r})")
        self.bridge = bridge
        self.n_coords = len(bridge.spans)
        self.length = bridge.length
        self._load = LOAD_DISTRIBUTION_FUNCTIONS[load_distribution]
        self._spans = np.asarray(bridge.spans)
        self._sup = list(bridge.supports)
        self._sine = load_distribution == "sine"

    def weights(self, X: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """Return (idx, w, wx, wf), P = 1."""
        X = np.asarray(X, dtype=float)
        j, xi, on = _span_of(self.bridge, X)
        l = self._spans[j]  # noqa: E741
        w = np.where(on, np.sin(np.pi * xi / l), 0.0)
        wx = np.where(on, np.pi / l * np.cos(np.pi * xi / l), 0.0)
        wf = np.where(on, self._load(xi, l), 0.0)
        return j[..., None], w[..., None], wx[..., None], wf[..., None]

    def curvature(self, X: np.ndarray) -> np.ndarray:
        """d^2/dx^2 of the sine shape, -(pi/l)^2 sin(pi x/l)."""
        X = np.asarray(X, dtype=float)
        j, xi, on = _span_of(self.bridge, X)
        l = self._spans[j]  # noqa: E741
        return np.where(on, -(np.pi / l) ** 2 * np.sin(np.pi * xi / l), 0.0)[..., None]

    def point(self, x: float) -> list[tuple[int, float, float, float]]:
        """Scalar version of :meth:`weights`."""
        sup = self._sup
        if not (0.0 <= x < sup[-1]):
            return []
        j = bisect.bisect_right(sup, x) - 1
        l = sup[j + 1] - sup[j]  # noqa: E741
        xi = x - sup[j]
        a = math.pi * xi / l
        s = math.sin(a)
        if self._sine:
            wf = s
        else:
            wf = 2.0 * xi / l if xi <= 0.5 * l else 2.0 * (l - xi) / l
        return [(j, s, math.pi / l * math.cos(a), wf)]


class HermiteShape:
    """Hermite beam elements; the wheel force reaches the nodes through the shape functions.

    ``dof_map`` gives, for each full mesh DOF (w_k, theta_k), its index in the bridge
    coordinate vector, or -1 where it is not a coordinate (a supported deflection).
    """

    def __init__(self, mesh: BeamMesh, dof_map: np.ndarray, n_coords: int) -> None:
        self.mesh = mesh
        self.dof_map = np.asarray(dof_map, dtype=int)
        self.n_coords = int(n_coords)
        self.length = float(mesh.x[-1] - mesh.x[0])
        self._x = [float(v) for v in mesh.x]
        self._elem_first = [int(v) for v in mesh.element_nodes[:, 0]]
        self._map = [int(v) for v in self.dof_map]

    def weights(self, X: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """Return (idx, w, wx, wf), P = 4."""
        dof, N, dN = self.mesh.interpolation(X)
        idx = self.dof_map[dof]
        keep = idx >= 0
        N = np.where(keep, N, 0.0)
        dN = np.where(keep, dN, 0.0)
        return np.where(keep, idx, 0), N, dN, N

    def curvature(self, X: np.ndarray) -> np.ndarray:
        """Second x-derivatives of the Hermite shape functions (linear within an element)."""
        e, xi, on = self.mesh.locate(X)
        L = self.mesh.x[e + 1] - self.mesh.x[e]
        ddN = np.stack([(12 * xi - 6) / L**2, (6 * xi - 4) / L, (6 - 12 * xi) / L**2,
                        (6 * xi - 2) / L], axis=-1)
        dof, _, _ = self.mesh.interpolation(X)
        keep = (self.dof_map[dof] >= 0) & on[..., None]
        return np.where(keep, ddN, 0.0)

    def point(self, x: float) -> list[tuple[int, float, float, float]]:
        """Scalar version of :meth:`weights`."""
        xs = self._x
        if not (xs[0] <= x <= xs[-1]):
            return []
        e = min(max(bisect.bisect_right(xs, x) - 1, 0), len(xs) - 2)
        L = xs[e + 1] - xs[e]
        xi = (x - xs[e]) / L
        x2, x3 = xi * xi, xi * xi * xi
        N = (1 - 3 * x2 + 2 * x3, L * (xi - 2 * x2 + x3), 3 * x2 - 2 * x3, L * (x3 - x2))
        dN = ((6 * x2 - 6 * xi) / L, 1 - 4 * xi + 3 * x2, (6 * xi - 6 * x2) / L, 3 * x2 - 2 * xi)
        n0 = self._elem_first[e]
        out = []
        for k in range(4):
            i = self._map[2 * n0 + k]
            if i >= 0:
                out.append((i, N[k], dN[k], N[k]))
        return out


class ModalShape:
    """A shape seen through a modal basis: q_full = Phi @ q_modal (Phi: (n_full, n_modes))."""

    def __init__(self, base: BridgeShape, Phi: np.ndarray) -> None:
        self.base = base
        self.Phi = np.asarray(Phi, dtype=float)
        self.n_coords = self.Phi.shape[1]
        self.length = base.length

    def weights(self, X: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """Return (idx, w, wx, wf), P = n_modes."""
        idx, w, wx, wf = self.base.weights(X)
        rows = self.Phi[idx]  # (..., P_base, n_modes)
        out = [np.einsum("...p,...pm->...m", a, rows) for a in (w, wx, wf)]
        midx = np.broadcast_to(np.arange(self.n_coords), out[0].shape)
        return midx, out[0], out[1], out[2]

    def curvature(self, X: np.ndarray) -> np.ndarray:
        """Curvature weights through the modal basis."""
        idx, _, _, _ = self.base.weights(X)
        return np.einsum("...p,...pm->...m", self.base.curvature(X), self.Phi[idx])

    def point(self, x: float) -> list[tuple[int, float, float, float]]:
        """Scalar version of :meth:`weights` (P = n_modes entries)."""
        pts = self.base.point(x)
        if not pts:
            return []
        rows = self.Phi[[p[0] for p in pts]]
        w, wx, wf = (np.array([p[k] for p in pts]) @ rows for k in (1, 2, 3))
        return list(zip(range(self.n_coords), w.tolist(), wx.tolist(), wf.tolist()))

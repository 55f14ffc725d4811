"""Bridge models built as Exudyn objects.

- classical (§2.1): one ``NodeGenericODE2`` with one coordinate per span (the mid-span
  deflection v_j) and an ``ObjectGenericODE2`` with M = diag(mu l_j / 2),
  K = inverse of the continuous beam's mid-span flexibility matrix (the paper's k11, k12
  for two spans) and the damping of Eq. (1) read as D = 2 omega_b M.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np

from .beam import midspan_flexibility
from .params import BridgeModel, BridgeParams, ClassicalModel
from .shapes import BridgeShape, ClassicalShape


@dataclass
class BridgeHandle:
    """A bridge in an Exudyn system.

    ``nodes`` carry the bridge coordinates q_b in order (what the contact couples to);
    ``shape`` maps positions to them; ``sensors`` record q_b and q_b' (one pair per node).
    """

    params: BridgeParams
    model: BridgeModel
    shape: BridgeShape
    nodes: list[Any]
    n_coords: int
    M: np.ndarray
    K: np.ndarray
    D: np.ndarray
    sensors: list[tuple[Any, Any]]
    constrained: list[int] = field(default_factory=list)  # system coordinates held at supports

    def deflection(self, x: np.ndarray, qb: np.ndarray) -> np.ndarray:
        """Deflection in m at positions x (n,) from coordinate records qb (T, nb): (T, n)."""
        idx, w, _, _ = self.shape.weights(np.asarray(x, dtype=float))
        return np.einsum("np,tnp->tn", w, qb[:, idx])


def classical_matrices(bridge: BridgeParams) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """M, K, D of the classical model (§2.1, §4.1) for any number of spans."""
    m_b = bridge.mu * np.asarray(bridge.spans) / 2.0
    M = np.diag(m_b)
    K = np.linalg.inv(midspan_flexibility(bridge))
    K = 0.5 * (K + K.T)  # symmetric to round-off
    D = 2.0 * bridge.omega_b * M
    return M, K, D


def build_bridge(mbs: Any, bridge: BridgeParams, model: BridgeModel) -> BridgeHandle:
    """Add the bridge to ``mbs`` as ``model`` describes it."""
    if isinstance(model, ClassicalModel):
        return _build_classical(mbs, bridge, model)
    raise ValueError(f"bridge model {model!r} is not available")


def _sensors(mbs: Any, nodes: list[Any]) -> list[tuple[Any, Any]]:
    import exudyn as exu
    from exudyn.itemInterface import SensorNode

    out = []
    for n in nodes:
        out.append(tuple(
            mbs.AddSensor(SensorNode(nodeNumber=n, storeInternal=True, writeToFile=False,
                                     outputVariableType=ovt))
            for ovt in (exu.OutputVariableType.Coordinates,
                        exu.OutputVariableType.Coordinates_t)))
    return out


def _build_classical(mbs: Any, bridge: BridgeParams, model: ClassicalModel) -> BridgeHandle:
    from exudyn.itemInterface import NodeGenericODE2, ObjectGenericODE2

    M, K, D = classical_matrices(bridge)
    n = M.shape[0]
    node = mbs.AddNode(NodeGenericODE2(name="bridge", referenceCoordinates=[0.0] * n,
                                       initialCoordinates=[0.0] * n,
                                       initialCoordinates_t=[0.0] * n,
                                       numberOfODE2Coordinates=n))
    mbs.AddObject(ObjectGenericODE2(name="bridge", nodeNumbers=[node], massMatrix=M,
                                    stiffnessMatrix=K, dampingMatrix=D))
    shape = ClassicalShape(bridge, model.load_distribution)
    return BridgeHandle(params=bridge, model=model, shape=shape, nodes=[node], n_coords=n,
                        M=M, K=K, D=D, sensors=_sensors(mbs, [node]))

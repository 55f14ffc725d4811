"""exu_vbi: vehicle-bridge interaction on the Exudyn multibody library.

Quick start::

    import exu_vbi as vbi
    res = vbi.simulate(speed_kmh=70)            # Tatra 815 on the paper's 2-DOF bridge
    print(res.extreme("mid1_min"))              # Table 1, classical column
    res.save("out70")                           # history.csv, extremes.csv, run.json
"""

__version__ = "0.1.0"

from .params import (  # noqa: E402
    BridgeParams,
    ClassicalModel,
    FemModel,
    MovingForce,
    MovingMass,
    QuarterCar,
    SolverSettings,
    SprungMass,
    Tatra815,
    VehicleState,
    paper_bridge,
    paper_initial_state,
    static_initial_state,
    tatra_815,
)
from .results import SimulationResult  # noqa: E402
from .road import HarmonicRoad, ISO8608Road, SmoothRoad, TabulatedRoad  # noqa: E402
from .simulation import build, simulate, solve  # noqa: E402
from .spec import RunSpec  # noqa: E402

__all__ = [
    "BridgeParams", "ClassicalModel", "FemModel", "MovingForce", "MovingMass", "QuarterCar",
    "SolverSettings", "SprungMass", "Tatra815", "VehicleState",
    "paper_bridge", "paper_initial_state", "static_initial_state", "tatra_815",
    "SimulationResult", "HarmonicRoad", "ISO8608Road", "SmoothRoad", "TabulatedRoad", "RunSpec",
    "build", "simulate", "solve", "__version__",
]

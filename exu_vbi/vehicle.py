"""Vehicles built from Exudyn items: the Tatra 815 (§3, Fig. 2) and simple load models.

Every vehicle hands its wheels to the one moving contact (:mod:`exu_vbi.contact`): a
moving constant force is a wheel with a static load and no tyre; the Tatra 815 is:

- body: ``ObjectRigidBody2D`` (bounce r1, pitch r2), at the centre of gravity;
- front axle: ``ObjectMassPoint2D`` (r3);
- rear tandem bogie: ``ObjectRigidBody2D`` (bounce r4, pitch r5) at the bogie centre;
- suspensions: ``ObjectConnectorCartesianSpringDamper`` acting vertically only (k1/b1 between
  the body point above the front axle and the axle, k2/b2 between the body point above the
  bogie centre and the bogie), preloaded so that the reference configuration is the static
  equilibrium under gravity (``LoadMassProportional`` on every body);
- tyres: three wheels handed to the moving contact (:mod:`exu_vbi.contact`), which carries
  their stiffness, damping and static load (the massless contact points of §3).

The vehicle travels in +x at constant speed: every node starts with the velocity e in x and
no element acts horizontally, so x(t) = x(0) + e t exactly. Exudyn's pitch angle phi is
counter-clockwise; the paper's pitch is r2 = -phi (the front goes down for r2 > 0).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from .contact import Wheels
from .params import MovingForce, MovingMass, QuarterCar, SprungMass, Tatra815, Vehicle, VehicleState

Series = dict[str, tuple[np.ndarray, str, str]]

AXLE_HEIGHT = 0.6  # m, reference height of the axles above the road (drawing only)
BODY_HEIGHT = 1.6  # m, reference height of the body's centre of gravity (drawing only)


@dataclass
class VehicleHandle:
    """The vehicle in an Exudyn system.

    ``coupling_nodes`` (named ``coupling_names``) carry the wheel coordinates the contact
    needs (``n_coords`` of them, in node order); ``sensors`` maps node names to
    (coordinates, velocities) sensor indices; ``series`` turns the recorded node coordinates
    into named output series; ``force_names`` label the wheels' contact forces.
    """

    params: Vehicle
    coupling_nodes: list[Any]
    coupling_names: list[str]
    n_coords: int
    wheels: Wheels
    nodes: dict[str, Any]
    force_names: tuple[str, ...]
    series: Callable[[dict[str, np.ndarray]], Series]
    sensors: dict[str, tuple[Any, Any]] = field(default_factory=dict)
    x_constraints: list[Any] = field(default_factory=list)


def build_vehicle(mbs: Any, vehicle: Vehicle, *, x0: float, speed: float,
                  state: VehicleState, static: bool = False) -> VehicleHandle:
    """Add ``vehicle`` to ``mbs``, its reference point (front axle) at x0 moving at ``speed``."""
    if isinstance(vehicle, Tatra815):
        return build_tatra(mbs, vehicle, x0=x0, speed=speed, state=state, static=static)
    if isinstance(vehicle, MovingForce):
        return build_force(vehicle)
    if isinstance(vehicle, MovingMass):
        return build_moving_mass(vehicle)
    if isinstance(vehicle, (SprungMass, QuarterCar)):
        return build_sprung(mbs, vehicle, x0=x0, speed=speed, state=state, static=static)
    raise ValueError(f"vehicle {vehicle!r} is not available")


def build_moving_mass(p: MovingMass) -> VehicleHandle:
    """An unsprung mass riding on the surface: a wheel with its weight and its inertia."""
    wheels = Wheels(names=("mass",), offset=np.zeros(1), k=np.zeros(1), c=np.zeros(1),
                    G=np.array([p.m * p.g]), vidx=np.zeros((1, 0), dtype=int),
                    vw=np.zeros((1, 0)), m=np.array([p.m]))
    return VehicleHandle(params=p, coupling_nodes=[], coupling_names=[], n_coords=0,
                         wheels=wheels, nodes={}, force_names=("F_kN",),
                         series=lambda q: {})


def build_sprung(mbs: Any, p: SprungMass | QuarterCar, *, x0: float, speed: float,
                 state: VehicleState, static: bool) -> VehicleHandle:
    """A one- or two-DOF quarter car of ``ObjectMassPoint2D`` and a spring-damper."""
    from exudyn.itemInterface import (
        LoadMassProportional,
        MarkerBodyMass,
        MarkerBodyPosition,
        MarkerNodeCoordinate,
        NodePoint2D,
        NodePointGround,
        ObjectConnectorCartesianSpringDamper,
        ObjectConnectorCoordinate,
        ObjectMassPoint2D,
    )

    e = 0.0 if static else speed
    r, rd = state.r, state.r_dot
    g = p.g
    if isinstance(p, SprungMass):
        levels = [("mass", p.m, AXLE_HEIGHT)]
        wheel_k, wheel_c, G = p.k, p.c, p.m * g
    else:
        levels = [("axle", p.m_u, AXLE_HEIGHT), ("body", p.m_s, BODY_HEIGHT)]
        wheel_k, wheel_c, G = p.k_t, p.c_t, (p.m_s + p.m_u) * g
    nodes: dict[str, Any] = {}
    bodies = []
    for k, (name, mass, height) in enumerate(levels):
        n = mbs.AddNode(NodePoint2D(name=name, referenceCoordinates=[x0, height],
                                    initialCoordinates=[0.0, r[k]],
                                    initialVelocities=[e, rd[k]]))
        o = mbs.AddObject(ObjectMassPoint2D(name=name, nodeNumber=n, mass=mass))
        mm = mbs.AddMarker(MarkerBodyMass(bodyNumber=o))
        mbs.AddLoad(LoadMassProportional(markerNumber=mm, loadVector=[0, -g, 0]))
        nodes[name] = n
        bodies.append(o)
    if isinstance(p, QuarterCar):
        m0 = mbs.AddMarker(MarkerBodyPosition(bodyNumber=bodies[0], localPosition=[0, 0, 0]))
        m1 = mbs.AddMarker(MarkerBodyPosition(bodyNumber=bodies[1], localPosition=[0, 0, 0]))
        S = p.m_s * g  # suspension preload: the reference configuration is the equilibrium
        mbs.AddObject(ObjectConnectorCartesianSpringDamper(
            name="suspension", markerNumbers=[m0, m1], stiffness=[0, p.k_s, 0],
            damping=[0, p.c_s, 0], offset=[0, BODY_HEIGHT - AXLE_HEIGHT + S / p.k_s, 0]))
    wheel_node = levels[0][0]
    wheels = Wheels(names=("wheel",), offset=np.zeros(1), k=np.array([wheel_k]),
                    c=np.array([wheel_c]), G=np.array([G]), vidx=np.array([[1]]),
                    vw=np.array([[1.0]]))
    names = [lv[0] for lv in levels]

    def series(q: dict[str, np.ndarray]) -> Series:
        return {f"{nm}_mm": (1e3 * q[nm][:, 1], "mm", f"vertical displacement of the {nm}")
                for nm in names}

    handle = VehicleHandle(params=p, coupling_nodes=[nodes[wheel_node]],
                           coupling_names=[wheel_node], n_coords=2, wheels=wheels, nodes=nodes,
                           force_names=("F_kN",), series=series)
    if static:
        nG = mbs.AddNode(NodePointGround())
        mG = mbs.AddMarker(MarkerNodeCoordinate(nodeNumber=nG, coordinate=0))
        for n in nodes.values():
            mx = mbs.AddMarker(MarkerNodeCoordinate(nodeNumber=n, coordinate=0))
            handle.x_constraints.append(
                mbs.AddObject(ObjectConnectorCoordinate(markerNumbers=[mG, mx])))
    _add_sensors(mbs, handle)
    return handle


def _add_sensors(mbs: Any, handle: VehicleHandle) -> None:
    """Coordinates and velocities of every vehicle node, stored in memory."""
    import exudyn as exu
    from exudyn.itemInterface import SensorNode

    for name, n in handle.nodes.items():
        handle.sensors[name] = tuple(
            mbs.AddSensor(SensorNode(nodeNumber=n, storeInternal=True, writeToFile=False,
                                     outputVariableType=ovt))
            for ovt in (exu.OutputVariableType.Coordinates,
                        exu.OutputVariableType.Coordinates_t))


def build_force(p: MovingForce) -> VehicleHandle:
    """A moving constant force: one wheel, no tyre, no Exudyn item of its own."""
    wheels = Wheels(names=("force",), offset=np.zeros(1), k=np.zeros(1), c=np.zeros(1),
                    G=np.array([p.P]), vidx=np.zeros((1, 0), dtype=int), vw=np.zeros((1, 0)))
    return VehicleHandle(params=p, coupling_nodes=[], coupling_names=[], n_coords=0,
                         wheels=wheels, nodes={}, force_names=("F_kN",),
                         series=lambda q: {})


def tatra_wheels(p: Tatra815) -> Wheels:
    """Wheels 6, 7, 8 of the Tatra 815 over the coupling coordinates [xF, yF, xR, yR, phiR].

    Front axle: y_F. Bogie axles c ahead of / behind the bogie centre: y_R +- c phi_R
    (phi_R = -r5, so the front bogie axle is at r4 - c r5 as in Eq. 9).
    """
    G6, G7, G8 = p.static_wheel_loads
    return Wheels(
        names=("front", "bogie_front", "bogie_rear"),
        offset=np.array(p.axle_offsets),
        k=np.array([p.k3, p.k4, p.k5]),
        c=np.array([p.b3, p.b4, p.b5]),
        G=np.array([G6, G7, G8]),
        vidx=np.array([[1, 1], [3, 4], [3, 4]]),
        vw=np.array([[1.0, 0.0], [1.0, p.c], [1.0, -p.c]]),
    )


def build_tatra(mbs: Any, p: Tatra815, *, x0: float, speed: float, state: VehicleState,
                static: bool = False) -> VehicleHandle:
    """Add the Tatra 815 to ``mbs`` with its front axle at x0 (m) moving at ``speed`` (m/s).

    ``static=True`` adds constraints on the horizontal coordinates (a static solve has no
    horizontal stiffness to hold them) and starts at rest.
    """
    import exudyn as exu
    from exudyn.itemInterface import (
        LoadMassProportional,
        MarkerBodyMass,
        MarkerBodyPosition,
        MarkerNodeCoordinate,
        NodePoint2D,
        NodeRigidBody2D,
        ObjectConnectorCartesianSpringDamper,
        ObjectConnectorCoordinate,
        ObjectMassPoint2D,
        ObjectRigidBody2D,
    )

    r, rd = state.r, state.r_dot
    e = 0.0 if static else speed
    s = p.s
    nB = mbs.AddNode(NodeRigidBody2D(
        name="body", referenceCoordinates=[x0 - p.a, BODY_HEIGHT, 0.0],
        initialCoordinates=[0.0, r[0], -r[1]], initialVelocities=[e, rd[0], -rd[1]]))
    oB = mbs.AddObject(ObjectRigidBody2D(name="body", nodeNumber=nB, mass=p.m1, inertia=p.I_y1))
    nF = mbs.AddNode(NodePoint2D(
        name="front_axle", referenceCoordinates=[x0, AXLE_HEIGHT],
        initialCoordinates=[0.0, r[2]], initialVelocities=[e, rd[2]]))
    oF = mbs.AddObject(ObjectMassPoint2D(name="front_axle", nodeNumber=nF, mass=p.m2))
    nR = mbs.AddNode(NodeRigidBody2D(
        name="bogie", referenceCoordinates=[x0 - s, AXLE_HEIGHT, 0.0],
        initialCoordinates=[0.0, r[3], -r[4]], initialVelocities=[e, rd[3], -rd[4]]))
    oR = mbs.AddObject(ObjectRigidBody2D(name="bogie", nodeNumber=nR, mass=p.m3, inertia=p.I_y3))

    mBodyFront = mbs.AddMarker(MarkerBodyPosition(bodyNumber=oB, localPosition=[p.a, 0, 0]))
    mBodyRear = mbs.AddMarker(MarkerBodyPosition(bodyNumber=oB, localPosition=[-p.b, 0, 0]))
    mFront = mbs.AddMarker(MarkerBodyPosition(bodyNumber=oF, localPosition=[0, 0, 0]))
    mBogie = mbs.AddMarker(MarkerBodyPosition(bodyNumber=oR, localPosition=[0, 0, 0]))

    # static suspension forces (statically determinate: the bogie is pivoted at its centre)
    S1 = p.g * p.m1 * p.b / s
    S2 = p.g * p.m1 * p.a / s
    H = BODY_HEIGHT - AXLE_HEIGHT
    # CartesianSpringDamper force on marker 1 is -k (p1 - p0 - offset): an offset of
    # H + S/k makes the spring push the body up with S in the reference configuration
    mbs.AddObject(ObjectConnectorCartesianSpringDamper(
        name="front_suspension", markerNumbers=[mFront, mBodyFront], stiffness=[0, p.k1, 0],
        damping=[0, p.b1, 0], offset=[0, H + S1 / p.k1, 0]))
    mbs.AddObject(ObjectConnectorCartesianSpringDamper(
        name="rear_suspension", markerNumbers=[mBogie, mBodyRear], stiffness=[0, p.k2, 0],
        damping=[0, p.b2, 0], offset=[0, H + S2 / p.k2, 0]))
    for o in (oB, oF, oR):
        mm = mbs.AddMarker(MarkerBodyMass(bodyNumber=o))
        mbs.AddLoad(LoadMassProportional(markerNumber=mm, loadVector=[0, -p.g, 0]))

    handle = VehicleHandle(params=p, coupling_nodes=[nF, nR],
                           coupling_names=["front_axle", "bogie"], n_coords=5,
                           wheels=tatra_wheels(p),
                           nodes={"body": nB, "front_axle": nF, "bogie": nR},
                           force_names=("F6_kN", "F7_kN", "F8_kN"), series=tatra_series)
    if static:
        nG = mbs.AddNode(exu.itemInterface.NodePointGround())
        mG = mbs.AddMarker(MarkerNodeCoordinate(nodeNumber=nG, coordinate=0))
        for n in (nB, nF, nR):
            mx = mbs.AddMarker(MarkerNodeCoordinate(nodeNumber=n, coordinate=0))
            handle.x_constraints.append(
                mbs.AddObject(ObjectConnectorCoordinate(markerNumbers=[mG, mx])))
    _add_sensors(mbs, handle)
    return handle


def tatra_series(q: dict[str, np.ndarray]) -> Series:
    """Named output series of the Tatra 815 from node coordinates (T, n) by node name.

    Returns name -> (values, unit, description); deflections up positive, in mm as in the paper.
    """
    body, front, bogie = q["body"], q["front_axle"], q["bogie"]
    return {
        "gc_mm": (1e3 * body[:, 1], "mm", "body centre of gravity r1 (point 3)"),
        "front_axle_mm": (1e3 * front[:, 1], "mm", "front axle r3 (point 4)"),
        "rear_axle_mm": (1e3 * bogie[:, 1], "mm", "rear axle = bogie centre r4 (point 5)"),
        "body_pitch_mrad": (-1e3 * body[:, 2], "mrad", "body pitch r2 (front down positive)"),
        "bogie_pitch_mrad": (-1e3 * bogie[:, 2], "mrad", "bogie pitch r5 (front down positive)"),
    }

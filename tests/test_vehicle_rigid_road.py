"""The Tatra 815 alone on a rigid road: equilibrium, free decay, and Eq. (9) itself."""

import numpy as np
import pytest

import exu_vbi as vbi
from exu_vbi.crosscheck import solve_classical_scipy

FAR = -2000.0  # m: the front axle starts so far before the bridge that it never reaches it


def test_started_in_equilibrium_it_stays_there():
    r = vbi.simulate(speed_kmh=70, initial_state="static", x0=FAR, t_end=3.0)
    for name in ("gc_mm", "front_axle_mm", "rear_axle_mm", "body_pitch_mrad",
                 "bogie_pitch_mrad"):
        # preloads balance gravity exactly: only round-off is left (1e-9 mm)
        assert np.abs(r[name]).max() < 1e-9, name
    for name in ("mid1_mm", "mid2_mm"):
        assert np.abs(r[name]).max() == 0.0
    G = vbi.tatra_815().static_wheel_loads
    assert -r["F6_kN"] == pytest.approx(1e-3 * G[0], rel=1e-12)
    assert -r["F8_kN"] == pytest.approx(1e-3 * G[2], rel=1e-12)


def test_paper_state_decays_without_drift():
    r = vbi.simulate(speed_kmh=70, x0=FAR, t_end=30.0)
    tail = r.time > 28.0
    for name in ("gc_mm", "front_axle_mm", "rear_axle_mm"):
        start = np.abs(r[name][:50]).max()
        # 30 s is ~ 40 decay times of the slowest (body) mode: nothing measurable may remain
        assert np.abs(r[name][tail]).max() < 1e-6 * start, name
    assert np.abs(r["x_front_m"][-1] - (FAR + 70 / 3.6 * 30.0)) < 1e-9


def test_exudyn_vehicle_reproduces_equation_9():
    # independent SciPy integration of Eq. (9) with u = 0
    r = vbi.simulate(speed_kmh=70, x0=FAR, t_end=3.0,
                     solver=vbi.SolverSettings(step=2.5e-4, output_step=1e-3))
    ref = solve_classical_scipy(bridge=vbi.paper_bridge(), vehicle=vbi.tatra_815(),
                                state=vbi.paper_initial_state(), speed_kmh=70, t_end=3.0,
                                t_eval=r.time, rtol=1e-10, atol=1e-13, method="DOP853",
                                bridge_on=False)
    for name, col in (("gc_mm", 0), ("front_axle_mm", 2), ("rear_axle_mm", 3)):
        err = np.abs(r[name] - 1e3 * ref.r[:, col]).max() / np.abs(1e3 * ref.r[:, col]).max()
        # generalized-alpha at 0.25 ms: second-order error ~1e-6; a wrong sign or lever
        # arm would give O(1)
        assert err < 2e-5, (name, err)
    err = np.abs(r["body_pitch_mrad"] - 1e3 * ref.r[:, 1]).max() / 3.535
    assert err < 2e-5

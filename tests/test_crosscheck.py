"""Exudyn against an independent SciPy solution of Eqs. (1), (9), (10) (exu_vbi.crosscheck)."""

import numpy as np
import pytest

import exu_vbi as vbi
from exu_vbi.crosscheck import solve_classical_scipy

SERIES = (("mid1_mm", "v", 0), ("mid2_mm", "v", 1), ("gc_mm", "r", 0),
          ("front_axle_mm", "r", 2), ("rear_axle_mm", "r", 3))


def _errors(res, ref):
    out = {}
    for name, part, col in SERIES:
        y = 1e3 * getattr(ref, part)[:, col]
        out[name] = np.abs(res[name] - y).max() / np.abs(y).max()
    return out


def _reference(res, distribution="sine", road=None, speed=70.0):
    return solve_classical_scipy(bridge=vbi.paper_bridge(), vehicle=vbi.tatra_815(),
                                 state=vbi.paper_initial_state(), speed_kmh=speed,
                                 t_end=res.time[-1], t_eval=res.time, rtol=1e-10, atol=1e-13,
                                 method="DOP853", load_distribution=distribution, road=road)


@pytest.mark.parametrize("distribution", ["sine", "linear"])
def test_generalized_alpha_matches_scipy(distribution):
    res = vbi.simulate(speed_kmh=70, model=vbi.ClassicalModel(load_distribution=distribution))
    for name, err in _errors(res, _reference(res, distribution)).items():
        # second-order generalized-alpha at 1 ms: 1.4e-4 measured on the bridge
        assert err < 3e-4, (name, err)


def test_dopri5_matches_scipy_closely():
    res = vbi.simulate(speed_kmh=70, solver="dopri5")
    for name, err in _errors(res, _reference(res)).items():
        assert err < 2e-5, (name, err)  # rtol 1e-7 and cubic output interpolation


def test_road_unevenness_enters_with_its_convective_rate():
    road = vbi.HarmonicRoad(amplitude=0.004, wavelength=8.0, start=-20.0, end=80.0)
    res = vbi.simulate(speed_kmh=50, road=road, solver="dopri5")
    errs = _errors(res, _reference(res, road=road, speed=50.0))
    smooth = vbi.simulate(speed_kmh=50, solver="dopri5")
    # the road changes the response by far more than the tolerance, so the test can fail
    assert np.abs(res["front_axle_mm"] - smooth["front_axle_mm"]).max() > 1.0
    for name, err in errs.items():
        assert err < 5e-5, (name, err)


def test_modal_fem_matches_an_independent_scipy_modal_solution():
    from exu_vbi.crosscheck import solve_modal_scipy

    res = vbi.simulate(speed_kmh=70, model=vbi.FemModel(n_modes=6), solver="dopri5",
                       t_end=0.8)
    ref = solve_modal_scipy(bridge=vbi.paper_bridge(), vehicle=vbi.tatra_815(),
                            state=vbi.paper_initial_state(), speed_kmh=70, t_end=res.time[-1],
                            t_eval=res.time, n_modes=6, rtol=1e-9, atol=1e-12)
    w = 1e3 * ref.w[:, 0]
    # both integrate the same 6-mode equations to ~1e-7; a wrong shape-function mapping or
    # convective term would be visible at 1e-3
    assert np.abs(res["mid1_mm"] - w).max() / np.abs(w).max() < 1e-5
    gc = 1e3 * ref.r[:, 0]
    assert np.abs(res["gc_mm"] - gc).max() / np.abs(gc).max() < 1e-5

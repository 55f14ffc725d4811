"""Solvers agree, and the default step is converged (70 km/h, classical bridge)."""

import pytest

import exu_vbi as vbi
from exu_vbi.paper import BRIDGE_ROWS
from exu_vbi.params import SolverSettings


@pytest.fixture(scope="module")
def runs():
    out = {m: vbi.simulate(speed_kmh=70, solver=m)
           for m in ("generalized_alpha", "newmark", "dopri5", "rk44")}
    out["ga_half"] = vbi.simulate(speed_kmh=70, solver=SolverSettings(step=5e-4,
                                                                      output_step=1e-3))
    out["newmark_half"] = vbi.simulate(
        speed_kmh=70, solver=SolverSettings(method="newmark", step=5e-4, output_step=1e-3))
    return out


@pytest.mark.parametrize("method", ["newmark", "dopri5", "rk44"])
@pytest.mark.parametrize("q", BRIDGE_ROWS)
def test_solvers_agree_on_midspan_extremes(runs, method, q):
    ref = runs["generalized_alpha"].extreme(q).value
    assert runs[method].extreme(q).value == pytest.approx(ref, rel=2e-3)  # issue 2: 0.2 %


@pytest.mark.parametrize("method", ["generalized_alpha", "newmark"])
@pytest.mark.parametrize("q", BRIDGE_ROWS)
def test_halving_the_step_changes_extremes_by_less_than_0_1_percent(runs, method, q):
    half = runs["ga_half" if method == "generalized_alpha" else "newmark_half"]
    assert half.extreme(q).value == pytest.approx(runs[method].extreme(q).value, rel=1e-3)


def test_explicit_output_lands_on_the_same_grid(runs):
    assert len(runs["dopri5"].time) == len(runs["generalized_alpha"].time)
    assert runs["dopri5"].time[-1] == pytest.approx(runs["generalized_alpha"].time[-1])
    assert runs["dopri5"].stats["steps"] < 0.5 * runs["generalized_alpha"].stats["steps"]

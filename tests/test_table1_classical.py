"""Table 1, classical column, 70 km/h (§7.2) and the load distribution choice (§2.1)."""

import pytest

import exu_vbi as vbi
from exu_vbi.paper import BRIDGE_ROWS, TABLE1, VEHICLE_ROWS


@pytest.fixture(scope="module")
def run70():
    return vbi.simulate(speed_kmh=70)


@pytest.mark.parametrize("q", BRIDGE_ROWS)
def test_bridge_extremes(run70, q):
    value, time = TABLE1[q].classical
    e = run70.extreme(q)
    # issue 2: 1.5 % and 0.01 s (the paper's MATLAB differs from the consistent sine model
    # by 0.25-1.1 %, VERIFICATION.md)
    assert e.value == pytest.approx(value, rel=0.015)
    assert e.time == pytest.approx(time, abs=0.01)


@pytest.mark.parametrize("q", VEHICLE_ROWS)
def test_vehicle_extremes(run70, q):
    value, time = TABLE1[q].classical
    e = run70.extreme(q)
    # issue 2: 0.5 % and 0.005 s (an independent solver lands within 0.02 %)
    assert e.value == pytest.approx(value, rel=0.005)
    assert e.time == pytest.approx(time, abs=0.005)


def test_linear_distribution_is_about_nine_percent_lower(run70):
    lin = vbi.simulate(speed_kmh=70, model=vbi.ClassicalModel(load_distribution="linear"))
    for q in ("mid1_min", "mid2_min"):
        drop = 1.0 - lin.extreme(q).value / run70.extreme(q).value
        assert 0.06 < drop < 0.11, (q, drop)  # "about 9 %" (VERIFICATION.md)
    for q in BRIDGE_ROWS:
        assert abs(lin.extreme(q).value) < 0.95 * abs(run70.extreme(q).value), q
    # VERIFICATION.md's independent solver: -1.045 mm with the hat function (3 digits)
    assert lin.extreme("mid1_min").value == pytest.approx(-1.045, abs=0.0015)

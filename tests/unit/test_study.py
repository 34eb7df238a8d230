"""Library functions behind the commands, checked against hand-built equivalents."""

import numpy as np
import pytest

from ridecli import config
from ridecli.config import to_vehicle
from ridecli.dampers import equivalent_coefficient
from ridecli.studies import load_setup, simulate
from ridecli.studies.records import design_constraints


@pytest.mark.slow
def test_equivalent_at_uses_the_eq8_coefficients():
    """Deriving the equivalent dampers by eq. (8) at a stroke equals setting those coefficients
    by hand."""
    stroke = ["run.equivalent_at.amplitude=0.003", "run.equivalent_at.frequency=1.7"]
    derived = simulate(load_setup(overrides=stroke, run_options={"method": "frequency"}))
    coefficients = {record["link"]: record["damping"] for record in derived.equivalent_damping}
    setup = load_setup()
    vehicle = config.to_vehicle(setup.vehicle)
    front = next(link for link in vehicle.links if link.name == "suspension.front")
    assert coefficients["suspension.front"] == pytest.approx(
        equivalent_coefficient(front.damper, 0.003, 1.7))
    by_hand = simulate(load_setup(
        overrides=[f"suspension.{side}.damping={coefficients[f'suspension.{side}']!r}"
                   for side in ("front", "rear")],
        run_options={"method": "frequency"}))
    for key in ("aw_seat", "sws_front", "dtl_rear"):
        assert derived.rows[0][key] == pytest.approx(by_hand.rows[0][key], rel=1e-12)


def test_constraints_of_the_original_design_by_hand():
    """Eqs. (24)-(25) with m_f = 4000 kg, m_r = 11188 kg, K = k/2 (docs/model.md)."""
    setup = load_setup()
    constraints = {c["constraint"]: c for c in design_constraints(
        setup.vehicle, to_vehicle(setup.vehicle), {"rear": np.array([0.4])}, [60.0])}
    g = 9.81
    expected = {
        "static_deflection_front": 4000 * g / (2 * 410000 / 2),
        "static_deflection_rear": 11188 * g / (2 * 1476000 / 2),
        "stiffness_ratio": 410000 / 1476000,
        "frequency_front": np.sqrt(410000 / 4000) / (2 * np.pi),
        "frequency_rear": np.sqrt(1476000 / 11188) / (2 * np.pi),
    }
    for name, value in expected.items():
        assert constraints[name]["value"] == pytest.approx(value, rel=1e-12)
        assert constraints[name]["satisfied"]  # the defaults satisfy (24)-(25) (spec sec. 5)
    ratio = constraints["stiffness_ratio"]
    assert ratio["lower"] == pytest.approx(0.6 * 4000 / 11188)
    assert ratio["upper"] == pytest.approx(0.8 * 4000 / 11188)
    rear = constraints["dtl_rear@60km/h"]
    assert rear["margin"] == pytest.approx(1 / 3 - 0.4) and not rear["satisfied"]


def test_a_linear_law_as_the_damper_is_the_linear_model():
    """A `linear` damper law is handled in C by every method: statlin then equals the exact
    frequency solution of the same coefficients, and the time method's nonlinear and
    equivalent runs are the same computation."""
    linear = [f"suspension.{side}.damper={{law: linear, c: {c}}}"
              for side, c in (("front", 12000), ("rear", 15000))]
    short = {"duration": 8.0, "transient": 2.0}
    statlin = simulate(load_setup(overrides=linear, run_options={"method": "statlin"}))
    exact = simulate(load_setup(overrides=linear, run_options={"method": "frequency"}))
    nonlinear = simulate(load_setup(overrides=linear, run_options=short))
    equivalent = simulate(load_setup(overrides=linear,
                                     run_options={**short, "damping": "equivalent"}))
    for key in ("aw_seat", "sws_front", "dtl_rear"):
        assert statlin.rows[0][key] == exact.rows[0][key]
        assert nonlinear.rows[0][key] == equivalent.rows[0][key]


def test_time_results_do_not_depend_on_the_chunking(monkeypatch):
    """Splitting a run's systems into kernel calls changes nothing: each system is integrated
    on its own."""
    from ridecli import responses

    setup = load_setup(run_options={"speeds": "40,80", "realisations": 3, "duration": 6.0,
                                    "transient": 1.0})
    whole = simulate(setup)
    monkeypatch.setattr(responses, "TIME_CHUNK", 4)
    chunked = simulate(setup)
    assert whole.rows == chunked.rows

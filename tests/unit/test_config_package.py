"""The config package by job (issue 10): light to import, each damper law's conversion to SI
against eq. (5) written out by hand, and the shipped defaults still found as package data."""

import subprocess
import sys

import pytest

from ridecli import config
from ridecli.config.vehicle import LinearLaw, PowerLaw, TableLaw, TextbookLaw

#: Modules that reading and validating a config must not load: the compiled kernel and its
#: compiler, plotting, the road's signal processing (issue 10's start-up figures).
HEAVY = ("numba", "matplotlib", "scipy.signal", "ridecli.solvers", "ridecli.responses",
         "ridecli.road")


def test_importing_the_config_package_loads_no_solver_numba_or_plotting():
    code = ("import sys, ridecli.config; "
            f"print(' '.join(m for m in {HEAVY!r} if m in sys.modules))")
    found = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                           check=True).stdout.split()
    assert found == []


def test_loading_and_validating_every_section_stays_light():
    """Validation builds the damper laws (a law the model refuses is refused with its path),
    still without the solvers; the vehicle's conversion is the first to need the model."""
    code = ("import sys; from ridecli import config; "
            "[config.load(s) for s in ('vehicle', 'road', 'run', 'optimise')]; "
            f"print(' '.join(m for m in {HEAVY!r} if m in sys.modules))")
    found = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                           check=True).stdout.split()
    assert found == []


def _eq5(c1, c2, c3, v_mm):
    """Eq. (5) as the paper writes it, v in mm/s: F = c1 [1 + c2 sgn v] |v|^c3 [N]."""
    sign = (v_mm > 0) - (v_mm < 0)
    return c1 * (1 + c2 * sign) * abs(v_mm) ** c3


# Velocities above the bleed velocity (1 mm/s), where eq. (5) holds as written [m/s].
VELOCITIES = (-0.5, -0.02, 0.01, 0.3)


@pytest.mark.parametrize("v", VELOCITIES)
def test_a_power_law_in_mm_per_s_gives_eq5_in_si(v):
    law = PowerLaw(law="power", c1=38.54, c2=1.487, c3=0.5996)
    # relative 1e-12: c1 * 1000^c3 and |v|^c3 round once each, far below any physical meaning
    assert law.to_damper().force(v) == pytest.approx(_eq5(38.54, 1.487, 0.5996, v * 1e3),
                                                     rel=1e-12)


@pytest.mark.parametrize("v", VELOCITIES)
def test_the_textbook_form_is_the_same_curve(v):
    """c = c1 c2 and eta = 1 / c2 (README's law table)."""
    law = TextbookLaw(law="textbook", c=38.54 * 1.487, eta=1 / 1.487, n=0.5996)
    # relative 1e-12: c and eta round-trip through c1 = c eta and c2 = 1 / eta
    assert law.to_damper().force(v) == pytest.approx(_eq5(38.54, 1.487, 0.5996, v * 1e3),
                                                     rel=1e-12)


def test_a_table_in_mm_per_s_and_a_linear_law_are_converted_to_si():
    table = TableLaw(law="table", velocity=[-500.0, 0.0, 500.0], force=[-1000.0, 0.0, 2000.0],
                     velocity_unit="mm/s").to_damper()
    assert table.velocities == (-0.5, 0.0, 0.5)
    assert table.force(0.25) == pytest.approx(1000.0, rel=1e-12)  # halfway up, exact but rounding
    linear = LinearLaw(law="linear", c=1500.0).to_damper()
    assert linear.force(0.2) == pytest.approx(300.0, rel=1e-12)  # one product, one rounding
    assert config.to_damper(None) is None


def test_the_built_in_defaults_are_the_package_data_files():
    from importlib import resources

    for section in ("vehicle", "road", "run", "optimise", "pareto"):
        path = resources.files("ridecli").joinpath("defaults", f"{section}.yaml")
        assert path.is_file()
        assert config.load(section)[1] == config.load(section, path)[1]

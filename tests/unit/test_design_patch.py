"""Design vectors patched into the original's model (ridecli/config/patch.py) against the
vehicles the VehicleBuilder builds and validates from the vehicle document."""

import numpy as np
import pytest

from ridecli import studies
from ridecli.config import VehicleBuilder
from ridecli.config.optimise import VariableConfig
from ridecli.errors import ConfigError
from ridecli.vehicle import assemble


@pytest.fixture(scope="module")
def setup():
    return studies.load_setup(sections=("vehicle", "road", "run", "optimise"))


def _patcher(setup, variables=None):
    variables = variables or setup.optimise.variables
    builder = VehicleBuilder(setup.documents["vehicle"], variables)
    lower, upper = builder.bounds(variables, lambda *path: "optimise config", "optimise")
    return builder, builder.patcher(lower, upper)


def _same_assembly(first, second):
    assert first.nonlinear == second.nonlinear
    for name in ("mass", "geometry", "road_selection", "stiffness", "damping", "occupant_row"):
        assert np.array_equal(getattr(first, name), getattr(second, name)), name


@pytest.mark.parametrize("damping", ["nonlinear", "equivalent"])
def test_patched_designs_are_the_built_vehicles(setup, damping):
    builder, patcher = _patcher(setup)
    assert patcher.patchable
    designs = np.random.default_rng(3).uniform(patcher.lower, patcher.upper, (5, 8))
    designs[0] = patcher.lower  # the corners too
    designs[1] = patcher.upper
    vehicles, assemblies = patcher.vehicles(designs, damping)
    for design, vehicle, assembly in zip(designs, vehicles, assemblies, strict=True):
        built = builder(design)
        assert vehicle == built  # every field, every law parameter, exactly
        _same_assembly(assembly, assemble(built, damping))


def test_a_design_outside_the_bounds_is_built_and_validated(setup):
    builder, patcher = _patcher(setup)
    outside = patcher.upper.copy()
    outside[3] = 0.9  # cf2: the law needs c2 > 1; the builder names the field
    with pytest.raises(ConfigError, match="c2"):
        patcher.vehicles(outside[None])
    beyond = patcher.upper * 1.05  # a valid design outside the box: built, not patched
    vehicles, _ = patcher.vehicles(beyond[None])
    assert vehicles[0] == builder(beyond)


def test_a_variable_of_the_bodies_is_not_patched(setup):
    cab = setup.documents["vehicle"]["bodies"]["cab"]["mass"]
    variables = {**setup.optimise.variables,
                 "cab": VariableConfig(path="bodies.cab.mass", lower=0.9 * cab, upper=1.1 * cab)}
    builder, patcher = _patcher(setup, variables)
    assert not patcher.patchable
    design = np.array(builder.original)  # the eight, then the cab's mass
    design[-1] = 1.05 * cab
    vehicles, assemblies = patcher.vehicles(design[None])
    assert vehicles[0] == builder(design)
    _same_assembly(assemblies[0], assemble(builder(design), "nonlinear"))


def test_bounds_whose_corner_is_invalid_patch_nothing(setup):
    builder = VehicleBuilder(setup.documents["vehicle"], setup.optimise.variables)
    lower = np.array(builder.original) * 0.9
    lower[3] = 0.5  # cf2 below 1 at the lower corner: designs near it are invalid
    patcher = builder.patcher(lower, np.array(builder.original) * 1.1)
    assert not patcher.patchable
    with pytest.raises(ConfigError, match="c2"):  # built, so refused with the field named
        patcher.vehicles(np.where(np.arange(8) == 3, 0.95, builder.original)[None])

"""Matrices assembled from bodies and links (issue 2, test 8)."""

import numpy as np
import pytest

from ridecli.vehicle import assemble, natural_frequencies, static_wheel_loads


@pytest.mark.parametrize("name", ["quarter_car", "truck", "tandem"])
def test_rigid_body_motions_deflect_no_link(name, request):
    """Heave of everything, road included, and a pitch of everything about x = 0 (the road
    tilted with it) leave every link undeflected: d = G z - E q = 0."""
    vehicle = request.getfixturevalue(name)
    assembly = assemble(vehicle)
    bodies = {body.name: body for body in vehicle.bodies}
    heave = np.array([1.0 if n.endswith(".z") else 0.0 for n in assembly.dof_names])
    deflection = assembly.geometry @ heave - assembly.road_selection @ np.ones(assembly.road_x.size)
    np.testing.assert_allclose(deflection, 0.0, atol=1e-12)  # exact up to rounding of x
    pitch = np.array([
        bodies[n.split(".")[0]].x if n.endswith(".z") else 1.0 for n in assembly.dof_names])
    if any(n.endswith(".theta") for n in assembly.dof_names):
        deflection = assembly.geometry @ pitch - assembly.road_selection @ assembly.road_x
        np.testing.assert_allclose(deflection, 0.0, atol=1e-12)


def test_quarter_car_matrices_by_hand(quarter_car):
    """M, K, C and the road input of the textbook two-mass model."""
    assembly = assemble(quarter_car, "equivalent")
    ks, cs, kt = 205000.0, 6000.0, 900000.0
    np.testing.assert_array_equal(assembly.mass, [2000.0, 303.5])
    np.testing.assert_allclose(assembly.stiffness_matrix, [[ks, -ks], [-ks, ks + kt]])
    np.testing.assert_allclose(assembly.damping_matrix, [[cs, -cs], [-cs, cs]])
    np.testing.assert_allclose(assembly.road_stiffness, [[0.0], [kt]])


def test_truck_pitch_stiffness_by_hand(truck):
    """Frame rows of K from the five links that touch the frame: sum k, sum k x, sum k x^2."""
    assembly = assemble(truck, "equivalent")
    z, theta = assembly.dof_names.index("frame.z"), assembly.dof_names.index("frame.theta")
    links = [(25000.0, 3.23), (25000.0, 1.60), (410000.0, 2.1), (1476000.0, -3.0)]
    stiffness = assembly.stiffness_matrix
    assert stiffness[z, z] == pytest.approx(sum(k for k, _ in links))
    assert stiffness[z, theta] == pytest.approx(sum(k * x for k, x in links))
    assert stiffness[theta, theta] == pytest.approx(sum(k * x * x for k, x in links))


def test_nonlinear_links_leave_the_linear_damping_matrix(truck):
    nonlinear = assemble(truck, "nonlinear")
    names = [truck.links[j].name for j in nonlinear.nonlinear]
    assert names == ["suspension.front", "suspension.rear"]
    assert np.all(nonlinear.damping[list(nonlinear.nonlinear)] == 0.0)


def test_static_wheel_loads(truck, tandem):
    g = 9.81
    np.testing.assert_allclose(static_wheel_loads(truck), [(4000 + 607) * g, (11188 + 1054) * g])
    # the bogie's two tyres share the rear axle's load; the beam's mass counts once
    np.testing.assert_allclose(static_wheel_loads(tandem),
                               [(4000 + 607) * g, (11188 + 1054) * g / 2, (11188 + 1054) * g / 2])


def test_quarter_car_natural_frequencies(quarter_car):
    """Against the closed-form eigenvalues of the 2x2 undamped problem."""
    ms, mu, ks, kt = 2000.0, 303.5, 205000.0, 900000.0
    a, b, c = ms * mu, -(ks * mu + (ks + kt) * ms), ks * kt
    roots = np.sort(np.roots([a, b, c]))
    np.testing.assert_allclose(natural_frequencies(assemble(quarter_car)),
                               np.sqrt(roots) / (2 * np.pi), rtol=1e-10)  # eigvalsh rounding

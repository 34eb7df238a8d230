"""``ride modes`` against results it did not produce: the quarter car's closed-form two-mass
frequencies, shapes and characteristic quartic; the truck's and the tandem's frequencies
from matrices this test builds from the config's numbers (energy functions, not the
assembly) by another eigen-solver; the damped modes by another linearisation of the
quadratic eigenproblem (QZ) and as roots of det(M s^2 + C s + K)."""

import numpy as np
import pytest
from conftest import CONFIGS

import ridecli
from ridecli import config

#: The solvers' rounding: eigh, eig and QZ of matrices of condition ~1e6 (stiffnesses 2e4 to
#: 4e6 N/m, masses 1e2 to 1e5 kg) agree to ~1e-12 relative in frequency; 1e-9 leaves three
#: decades for the different routes and is still far below any physical question.
RTOL = 1e-9


def _quarter_car():
    """m_s, m_u [kg], k_s, c_s, k_t [N/m, N s/m] read from configs/quarter-car.yaml."""
    document = config.read_yaml(CONFIGS / "quarter-car.yaml")
    suspension, tyre = document["suspension"]["front"], document["tyre"]["front"]
    return (document["bodies"]["body"]["mass"], document["bodies"]["wheel"]["mass"],
            suspension["stiffness"], suspension["damping"], tyre["stiffness"])


def test_quarter_car_against_the_two_mass_closed_form():
    """Undamped two-mass model (Gillespie, Fundamentals of Vehicle Dynamics, 1992, ch. 6;
    Wong, Theory of Ground Vehicles, 4th ed., 7.2.1): with x_u / x_s = r,
    m_s m_u w^4 - (m_s (k_s + k_t) + m_u k_s) w^2 + k_s k_t = 0, and
    r = (k_s - m_s w^2) / k_s from the body's equation; the body's kinetic energy share is
    m_s / (m_s + m_u r^2)."""
    m_s, m_u, k_s, _, k_t = _quarter_car()
    b = m_s * (k_s + k_t) + m_u * k_s
    discriminant = np.sqrt(b * b - 4 * m_s * m_u * k_s * k_t)
    omega_squared = np.array([(b - discriminant), (b + discriminant)]) / (2 * m_s * m_u)
    result = ridecli.modes(vehicle=CONFIGS / "quarter-car.yaml")
    frequencies = [row["frequency"] for row in result.rows]
    np.testing.assert_allclose(frequencies, np.sqrt(omega_squared) / (2 * np.pi), rtol=RTOL)
    ratio = (k_s - m_s * omega_squared) / k_s
    body_share = m_s / (m_s + m_u * ratio**2)
    np.testing.assert_allclose([row["energy_body"] for row in result.rows], body_share,
                               rtol=RTOL)
    assert [row["name"] for row in result.rows] == ["body bounce", "wheel hop"]
    shapes = {(s["mode"], s["body"]): s["amplitude"] for s in result.shapes}
    for mode, expected in zip((1, 2), ratio, strict=True):  # the shapes' ratio x_u / x_s
        assert shapes[(mode, "wheel")] / shapes[(mode, "body")] == pytest.approx(expected,
                                                                                 rel=RTOL)


def test_quarter_car_damped_modes_are_the_roots_of_its_characteristic_quartic():
    """det(M s^2 + C s + K) = m_s m_u s^4 + c_s (m_s + m_u) s^3 + (m_s (k_s + k_t) + m_u k_s)
    s^2 + c_s k_t s + k_s k_t (no tyre damping), expanded by hand; its roots by numpy.roots
    (a companion matrix)."""
    m_s, m_u, k_s, c_s, k_t = _quarter_car()
    roots = np.roots([m_s * m_u, c_s * (m_s + m_u), m_s * (k_s + k_t) + m_u * k_s, c_s * k_t,
                      k_s * k_t])
    upper = sorted(roots[roots.imag > 0], key=abs)
    result = ridecli.modes(vehicle=CONFIGS / "quarter-car.yaml")
    damped = result.damped_modes
    assert [mode["kind"] for mode in damped] == ["oscillating"] * 2
    np.testing.assert_allclose([mode["natural_frequency"] for mode in damped],
                               np.abs(upper) / (2 * np.pi), rtol=RTOL)
    np.testing.assert_allclose([mode["damping_ratio"] for mode in damped],
                               [-root.real / abs(root) for root in upper], rtol=RTOL)
    np.testing.assert_allclose([row["damped_frequency"] for row in result.rows],
                               [root.imag / (2 * np.pi) for root in upper], rtol=RTOL)


def test_overdamped_quarter_car_lists_real_modes_without_a_frequency():
    """A damper of 200 kN s/m (critical for the body on its spring is 2 sqrt(k_s m_s) = 40 kN
    s/m) locks the wheel to the body: the quartic has two real roots (the relative motion,
    overdamped), listed with their decay rates, none dropped, and one complex pair, both
    masses on the tyre, whose shape is the undamped bounce's (the row it is paired with); the
    wheel hop's row is left without a damped frequency."""
    m_s, m_u, k_s, _, k_t = _quarter_car()
    c_s = 200000.0
    roots = np.roots([m_s * m_u, c_s * (m_s + m_u), m_s * (k_s + k_t) + m_u * k_s, c_s * k_t,
                      k_s * k_t])
    real = np.sort(-roots[np.abs(roots.imag) < 1e-9 * np.abs(roots)].real)
    assert real.size == 2  # the closed form's own verdict
    result = ridecli.modes(vehicle=CONFIGS / "quarter-car.yaml",
                           overrides=[f"suspension.front.damping={c_s}"])
    overdamped = [mode for mode in result.damped_modes if mode["kind"] == "overdamped"]
    assert len(result.damped_modes) == 3  # one complex pair and two real eigenvalues
    np.testing.assert_allclose(sorted(mode["decay_rate"] for mode in overdamped), real,
                               rtol=RTOL)
    assert all(mode["natural_frequency"] is None and mode["damping_ratio"] is None
               for mode in overdamped)
    assert [row["damped_frequency"] is None for row in result.rows] == [False, True]
    pair = roots[roots.imag > 1e-9 * np.abs(roots)]
    assert result.rows[0]["damped_frequency"] == pytest.approx(pair[0].imag / (2 * np.pi),
                                                               rel=RTOL)
    assert any("overdamped" in note for note in result.notes)


def _coordinates(document):
    """Coordinates (body, kind) and masses of a vehicle document, with each body's x [m]."""
    bodies = document["bodies"]
    x = {name: body["x"] + (bodies[body["relative_to"]]["x"] if "relative_to" in body else 0.0)
         for name, body in bodies.items()}
    coordinates, masses = [], []
    for name, body in bodies.items():
        coordinates.append((name, "z"))
        masses.append(body["mass"])
        if "pitch_inertia" in body:
            coordinates.append((name, "theta"))
            masses.append(body["pitch_inertia"])
    return coordinates, np.array(masses, dtype=float), x


def _links(document, x):
    """(stiffness, damping, upper (body, x), lower (body or None, x)) of every link."""
    links = []
    for group in ("seat", "cab_mount", "suspension", "tyre"):
        entries = document.get(group, {})
        if "upper" in entries:  # the seat group is one link, not a mapping of links
            entries = {"seat": entries}
        for link in entries.values():
            upper = link["upper"]
            upper_x = upper.get("x", x[upper["body"]] + upper.get("offset", 0.0))
            lower = link.get("lower", {"body": upper["body"]})
            lower_body = None if lower["body"] == "road" else lower["body"]
            lower_x = lower.get("x", upper_x)
            links.append((link["stiffness"], link["damping"], (upper["body"], upper_x),
                          (lower_body, lower_x)))
    return links


def _matrices(name):
    """M, K and C of ``configs/<name>.yaml`` from its numbers: K and C as the Hessians of the
    strain energy V = 1/2 sum k d^2 and of the dissipation function 1/2 sum c d'^2, each
    link's deflection d = (z_u + (x_u - x_bu) theta_u) - (z_l + (x_l - x_bl) theta_l)
    computed point by point, by polarisation: H_ij = F(e_i + e_j) - F(e_i) - F(e_j)
    (exact for a quadratic form)."""
    document = config.read_yaml(CONFIGS / f"{name}.yaml")
    coordinates, masses, x = _coordinates(document)
    links = _links(document, x)
    index = {coordinate: i for i, coordinate in enumerate(coordinates)}

    def displacement(q, body, at):
        if body is None:
            return 0.0  # the road, at rest
        pitch = index.get((body, "theta"))
        return q[index[(body, "z")]] + (0.0 if pitch is None else (at - x[body]) * q[pitch])

    def energy(q, coefficient):
        return 0.5 * sum(link[coefficient] * (displacement(q, *link[2])
                                              - displacement(q, *link[3])) ** 2
                         for link in links)

    n = len(coordinates)
    unit = np.eye(n)
    hessians = []
    for coefficient in (0, 1):
        hessian = np.empty((n, n))
        for i in range(n):
            for j in range(n):
                hessian[i, j] = (energy(unit[i] + unit[j], coefficient)
                                 - energy(unit[i], coefficient) - energy(unit[j], coefficient))
        hessians.append(hessian)
    return np.diag(masses), hessians[0], hessians[1]


@pytest.mark.parametrize("name", ["vehicle", "tandem"])
def test_undamped_frequencies_against_an_independent_eigen_solution(name):
    """sqrt of the eigenvalues of M^-1 K (numpy.linalg.eigvals, a nonsymmetric solver) of the
    test's own matrices against the study's (scipy.linalg.eigh of the assembly's)."""
    mass, stiffness, _ = _matrices(name)
    expected = np.sort(np.sqrt(np.linalg.eigvals(np.linalg.solve(mass, stiffness)).real))
    result = ridecli.modes(vehicle=CONFIGS / f"{name}.yaml")
    frequencies = np.array([row["frequency"] for row in result.rows])
    np.testing.assert_allclose(frequencies, expected / (2 * np.pi), rtol=RTOL)


@pytest.mark.parametrize("name", ["vehicle", "tandem"])
def test_damped_modes_against_the_quadratic_eigenproblem(name):
    """The study's damped modes (eig of the first-order state matrix) against the second
    companion linearisation A v = s B v, A = [[-K, 0], [0, M]], B = [[C, M], [M, 0]] of
    (M s^2 + C s + K) u = 0 (Tisseur & Meerbergen, SIAM Review 43, 2001, eq. 3.6), solved by
    the QZ algorithm (scipy.linalg.eigvals with B), from the test's matrices; and each as a
    root of det(M s^2 + C s + K): the smallest singular value of that matrix is ~0."""
    from scipy import linalg

    mass, stiffness, damping = _matrices(name)
    n = mass.shape[0]
    zero = np.zeros((n, n))
    roots = linalg.eigvals(np.block([[-stiffness, zero], [zero, mass]]),
                           np.block([[damping, mass], [mass, zero]]))
    upper = sorted(roots[roots.imag > 1e-9 * np.abs(roots)], key=abs)
    result = ridecli.modes(vehicle=CONFIGS / f"{name}.yaml")
    damped = result.damped_modes
    assert all(mode["kind"] == "oscillating" for mode in damped)  # no real root: none lost
    np.testing.assert_allclose([mode["natural_frequency"] for mode in damped],
                               np.abs(upper) / (2 * np.pi), rtol=RTOL)
    np.testing.assert_allclose([mode["damping_ratio"] for mode in damped],
                               [-root.real / abs(root) for root in upper], rtol=RTOL)
    for mode in damped:
        omega = 2 * np.pi * mode["natural_frequency"]
        zeta = mode["damping_ratio"]
        s = omega * complex(-zeta, np.sqrt(1.0 - zeta**2))
        matrix = mass * s**2 + damping * s + stiffness
        singular = np.linalg.svd(matrix, compute_uv=False)
        # rounding of s (1e-15 relative) moves the smallest singular value by ~1e-15 of the
        # largest; 1e-9 is far below the gap to a non-root (the next root differs by > 1 %)
        assert singular[-1] < 1e-9 * singular[0]


def test_energy_shares_of_every_mode_add_up_to_one():
    """Each mode's kinetic energy shares over the bodies partition it (the rows and the damped
    modes alike), and the truck's axle hops are the axles' (over 98 % of their energy)."""
    result = ridecli.modes()
    keys = [key for key in result.units if key.startswith("energy_")]
    for record in [*result.rows, *result.damped_modes]:
        assert sum(record[key] for key in keys) == pytest.approx(1.0, rel=1e-12)
    names = {row["name"]: row for row in result.rows}
    assert names["front axle hop"]["energy_front_axle"] > 0.98
    assert names["rear axle hop"]["energy_rear_axle"] > 0.98
    assert names["frame bounce"]["energy_frame"] > 0.98

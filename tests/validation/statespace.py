"""An independent state-space model of an assembled vehicle on the eq. (3) road.

States: coordinates, their rates, the road's OU state under the leading contact and, for each
delayed contact, the states of an [N/N] Pade approximant of its delay. The stationary covariance
solves the Lyapunov equation ``A P + P A^T + B S B^T = 0`` with ``S = 1/2``: the two-sided
intensity of white noise of one-sided PSD 1 (spec section 4).
"""

from math import factorial

import numpy as np
from scipy import linalg, signal


def pade_coefficients(order, delay):
    """Numerator and denominator (highest power first) of the [N/N] Pade approximant of
    exp(-s tau) (e.g. Franklin, Powell & Emami-Naeini, Feedback Control, sec. 5.6)."""
    c = [factorial(2 * order - k) * factorial(order)
         / (factorial(2 * order) * factorial(k) * factorial(order - k)) for k in range(order + 1)]
    numerator = [c[k] * (-delay) ** k for k in range(order + 1)][::-1]
    denominator = [c[k] * delay**k for k in range(order + 1)][::-1]
    return np.array(numerator), np.array(denominator)


def pade_phase(order):
    """A ``phase(omega, delays)`` function for ``frequency.solve`` using the Pade approximant."""

    def phase(omega, delays):
        out = np.ones((delays.shape[0], omega.size, delays.shape[1]), dtype=complex)
        s = 1j * omega
        for b in range(delays.shape[0]):
            for i in range(delays.shape[1]):
                if delays[b, i] > 0:
                    num, den = pade_coefficients(order, delays[b, i])
                    out[b, :, i] = np.polyval(num, s) / np.polyval(den, s)
        return out

    return phase


def covariance_model(assembly, spectrum, speed, order):
    """State matrices and output maps of one assembled vehicle at ``speed`` [m/s].

    Returns
    -------
    dict with ``P`` (stationary covariance) and the output rows ``deflection`` (L, nx),
    ``occupant_acceleration`` (nx,).
    """
    n = assembly.mass.size
    r = assembly.road_x.size
    delays = (assembly.road_x[0] - assembly.road_x) / speed
    alpha = 2 * np.pi * speed * spectrum.nq
    beta = 2 * np.pi * spectrum.n0 * np.sqrt(spectrum.gq_n0 * speed)
    blocks = []
    for i in range(r):
        if delays[i] > 0:
            a, b, c, d = signal.tf2ss(*pade_coefficients(order, delays[i]))
            blocks.append((a, b[:, 0], c[0], float(d[0, 0])))
        else:
            blocks.append(None)
    n_pade = sum(block[0].shape[0] for block in blocks if block is not None)
    nx = 2 * n + 1 + n_pade
    road_state = 2 * n
    q = np.zeros((r, nx))  # elevation under each contact, from the state
    q_rate = np.zeros((r, nx))
    q_rate_noise = np.zeros(r)
    a_matrix = np.zeros((nx, nx))
    b_vector = np.zeros(nx)
    a_matrix[road_state, road_state] = -alpha
    b_vector[road_state] = beta
    offset = road_state + 1
    for i, block in enumerate(blocks):
        if block is None:
            q[i, road_state] = 1.0
            q_rate[i, road_state] = -alpha
            q_rate_noise[i] = beta
            continue
        a, b, c, d = block
        k = a.shape[0]
        states = slice(offset, offset + k)
        a_matrix[states, states] = a
        a_matrix[states, road_state] = b
        q[i, states] = c
        q[i, road_state] = d
        q_rate[i, states] = c @ a
        q_rate[i, road_state] = c @ b - d * alpha
        q_rate_noise[i] = d * beta
        offset += k
    stiffness, damping = assembly.stiffness_matrix, assembly.damping_matrix
    road_stiffness, road_damping = assembly.road_stiffness, assembly.road_damping
    inverse_mass = np.diag(1.0 / assembly.mass)
    acceleration = np.zeros((n, nx))
    acceleration[:, :n] = -stiffness
    acceleration[:, n:2 * n] = -damping
    acceleration += road_stiffness @ q + road_damping @ q_rate
    acceleration = inverse_mass @ acceleration
    acceleration_noise = inverse_mass @ road_damping @ q_rate_noise
    a_matrix[:n, n:2 * n] = np.eye(n)
    a_matrix[n:2 * n] = acceleration
    b_vector[n:2 * n] = acceleration_noise
    covariance = linalg.solve_continuous_lyapunov(a_matrix, -0.5 * np.outer(b_vector, b_vector))
    deflection = np.zeros((assembly.stiffness.size, nx))
    deflection[:, :n] = assembly.geometry
    deflection -= assembly.road_selection @ q
    occupant = assembly.occupant_row @ acceleration
    assert abs(assembly.occupant_row @ acceleration_noise) < 1e-12  # finite seat acceleration
    return {"P": covariance, "deflection": deflection, "occupant_acceleration": occupant}


def output_std(model, row):
    """Standard deviation of the output ``row @ x``."""
    return float(np.sqrt(row @ model["P"] @ row))

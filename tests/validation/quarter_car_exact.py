"""The quarter car of configs/quarter-car.yaml with linear damping, from first principles: its
stationary responses on the eq. (3) road by the closed-form solution of its 2x2 frequency
response, written without any of ride's code (the reference of tests/validation/test_pareto.py
and test_sensitivity.py)."""

import numpy as np

BODY, WHEEL, TYRE = 2000.0, 303.5, 900000.0  # [kg], [kg], [N/m]
GQ_N0, N0, NQ = 256e-6, 0.1, 0.011  # ISO 8608 class C [m^3], [cycles/m], eq. (3) [cycles/m]
GRAVITY = 9.81  # [m/s^2]


def exact_objectives(stiffness, damping, speed):
    """aw_seat [m/s^2] (eqs. 15-17, the paper's asymptotic weighting over 0.5-80 Hz) and
    dtl_front [-] of the two-DOF quarter car, for arrays of designs, by direct quadrature of
    |H|^2 times eq. (3)'s road PSD on a fine grid (the 2x2 system solved in closed form)."""
    stiffness, damping = np.asarray(stiffness)[:, None], np.asarray(damping)[:, None]

    def responses(f):
        w = 2 * np.pi * f
        link = stiffness + 1j * w * damping
        a11, a22 = -w**2 * BODY + link, -w**2 * WHEEL + link + TYRE
        det = a11 * a22 - link**2
        body, wheel = link * TYRE / det, a11 * TYRE / det  # per unit road displacement
        road = GQ_N0 * N0**2 / ((f / speed) ** 2 + NQ**2) / speed  # [m^2/Hz]
        return body, wheel, road

    f = np.geomspace(0.5, 80, 8001)  # 1.3e-3 Hz apart at 2 Hz; the resonances' widths > 0.07 Hz
    weight = np.select([f < 2, f < 4, f < 12.5], [0.5, f / 4, 1.0], 12.5 / f)
    body, _, road = responses(f)
    aw = np.sqrt(np.trapezoid(weight**2 * np.abs((2 * np.pi * f) ** 2 * body) ** 2 * road,
                              f, axis=1))
    f = np.geomspace(1e-3, 1000, 8001)
    _, wheel, road = responses(f)
    load = (BODY + WHEEL) * GRAVITY
    integrand = np.abs(TYRE * (wheel - 1)) ** 2 * road / load**2
    # beyond 1000 Hz the wheel is still, the integrand TYRE^2 road / load^2 ~ 1/f^2: its tail
    tail = (TYRE / load) ** 2 * GQ_N0 * N0**2 * speed / f[-1]
    dtl = np.sqrt(np.trapezoid(integrand, f, axis=1) + tail)
    return aw, dtl

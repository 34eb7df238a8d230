"""Eqs. (6)-(8): the energy a damper law dissipates over a sinusoidal stroke, and the linear
coefficient that dissipates the same (numerically for any law, in closed form for the
unregularised power law). Laws: :mod:`ridecli.dampers`.
"""

from __future__ import annotations

import numpy as np

_SQRT_PI = np.sqrt(np.pi)


def dissipated_energy(law, amplitude, angular_frequency):
    """Energy one damper dissipates in one cycle of ``x = X sin(w t)``, eq. (6)-(7).

    Parameters
    ----------
    law : damper law
        Any object with a ``force(v)`` method.
    amplitude : float
        Stroke amplitude X [m].
    angular_frequency : float
        w [rad/s].

    Returns
    -------
    float
        W_d = integral over one period of F(v) v dt [J].
    """
    from scipy import integrate

    peak = amplitude * angular_frequency

    def integrand(phase):
        velocity = peak * np.cos(phase)
        return float(law.force(velocity)) * velocity / angular_frequency

    bleed = getattr(law, "v_bleed", 0.0)
    points = []
    if 0.0 < bleed < peak:
        angle = np.arccos(bleed / peak)
        points = [angle, np.pi - angle, np.pi + angle, 2 * np.pi - angle]
    value, _ = integrate.quad(integrand, 0.0, 2 * np.pi, points=points or None, limit=200,
                              epsabs=0.0, epsrel=1e-11)
    return value


def equivalent_coefficient(law, amplitude, frequency):
    """Energy-equivalent linear coefficient, eq. (8): ``c_e = W_d / (pi w X^2)``.

    Parameters
    ----------
    law : damper law
    amplitude : float
        Stroke amplitude X [m].
    frequency : float
        Stroke frequency [Hz].

    Returns
    -------
    float
        c_e [N s/m].
    """
    omega = 2 * np.pi * frequency
    return dissipated_energy(law, amplitude, omega) / (np.pi * omega * amplitude**2)


def power_law_equivalent_closed_form(c1, c2, c3, amplitude, frequency):
    """Closed form of eq. (8) for the unregularised power law (``v_bleed = 0``).

    Over a symmetric stroke cycle the even part ``c1 |v|^c3`` of eq. (5) does no net work, so
    ``W_d = c1 c2 integral |v|^(c3+1) dt`` and
    ``c_e = 2 c1 c2 (X w)^(c3-1) Gamma(c3/2 + 1) / (sqrt(pi) Gamma(c3/2 + 3/2))``.

    Parameters
    ----------
    c1 : float
        Force coefficient for ``v`` in m/s [N/(m/s)^c3].
    c2 : float
        Asymmetry coefficient [-].
    c3 : float
        Velocity exponent [-].
    amplitude : float
        X [m].
    frequency : float
        [Hz].

    Returns
    -------
    float
        c_e [N s/m].
    """
    from scipy import special

    omega = 2 * np.pi * frequency
    ratio = special.gamma(c3 / 2 + 1) / special.gamma(c3 / 2 + 1.5)
    return 2 * c1 * c2 * (amplitude * omega) ** (c3 - 1) * ratio / _SQRT_PI

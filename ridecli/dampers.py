"""Damper laws: linear, the paper's power law (eq. 5) and a tabulated curve; eqs. (6)-(8).

Every law works in SI units: relative velocity ``v`` in [m/s] (extension positive) and force
``F`` in [N], positive in extension. The force on the link's upper body is ``-F`` and on its
lower body ``+F`` (spec section 3). The paper's parameters are given for ``v`` in mm/s; the
conversion happens once, in :meth:`PowerLawDamper.from_paper`.

Every law offers

- ``force(v)``: the force-velocity curve, vectorised;
- ``gaussian_linearisation(sigma)``: the statistical-linearisation coefficient
  ``E[dF/dv]`` and the mean force ``E[F]`` for a zero-mean Gaussian velocity of standard deviation
  ``sigma`` (both in closed form);
- ``kernel_parameters()``: a fixed-length description for the compiled time-domain kernel.

Eqs. (6)-(8), the energy-equivalent linear coefficient of a law, are
:mod:`ridecli.damper_equivalence` (re-exported here).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ridecli.damper_equivalence import (  # noqa: F401  (re-exported: imported from here)
    dissipated_energy,
    equivalent_coefficient,
    power_law_equivalent_closed_form,
)
from ridecli.errors import ModelError

#: Law codes understood by the compiled time-domain kernel (``solvers/time.py``).
KERNEL_POWER = 0
KERNEL_TABLE = 1

_SQRT_PI = np.sqrt(np.pi)


@dataclass(frozen=True)
class LinearDamper:
    """Viscous damper ``F = c v``.

    Parameters
    ----------
    c : float
        Damping coefficient [N s/m].
    """

    c: float

    def force(self, v):
        """Force at relative velocity ``v`` [m/s]; returns [N]."""
        return self.c * np.asarray(v, dtype=float)

    def gaussian_linearisation(self, sigma):
        """Return ``(E[dF/dv], E[F])`` for ``v ~ N(0, sigma^2)``: [N s/m], [N]."""
        sigma = np.asarray(sigma, dtype=float)
        return np.full_like(sigma, self.c), np.zeros_like(sigma)


@dataclass(frozen=True)
class PowerLawDamper:
    """The paper's nonlinear damper, eq. (5): ``F = c1 [1 + c2 sgn(v)] |v|^c3``.

    Below the bleed velocity the force is linear in ``v`` and continuous with the power law at
    ``|v| = v_bleed`` on each side (spec section 3, regularisation of the infinite slope of
    ``|v|^c3`` at ``v = 0`` when ``c3 < 1``).

    Parameters
    ----------
    c1 : float
        Force coefficient for ``v`` in m/s [N/(m/s)^c3].
    c2 : float
        Asymmetry coefficient; must exceed 1 so that the force opposes the motion [-].
    c3 : float
        Velocity exponent [-].
    v_bleed : float
        Bleed velocity below which the law is linear [m/s]; 0 disables the regularisation.
    """

    c1: float
    c2: float
    c3: float
    v_bleed: float = 1e-3

    def __post_init__(self):
        if not self.c2 > 1.0:
            raise ModelError(
                f"power-law damper: c2 must be greater than 1 so that the force opposes the "
                f"motion in compression (eq. 5), got c2 = {self.c2}"
            )
        if not (self.c1 > 0 and self.c3 > 0 and self.v_bleed >= 0):
            raise ModelError(
                f"power-law damper: need c1 > 0, c3 > 0, v_bleed >= 0, got c1 = {self.c1}, "
                f"c3 = {self.c3}, v_bleed = {self.v_bleed}"
            )

    @classmethod
    def from_paper(cls, c1, c2, c3, v_bleed, velocity_scale=1e3):
        """Build from parameters given for velocities in another unit.

        Parameters
        ----------
        c1, c2, c3 : float
            Eq. (5) parameters with ``v`` measured in the unit ``1 m/s * velocity_scale``
            (the paper's mm/s: ``velocity_scale = 1000``) [N/(unit)^c3], [-], [-].
        v_bleed : float
            Bleed velocity in the same unit.
        velocity_scale : float
            Number of velocity units in 1 m/s [-].
        """
        return cls(
            c1=c1 * velocity_scale**c3, c2=c2, c3=c3, v_bleed=v_bleed / velocity_scale
        )

    @classmethod
    def from_textbook(cls, c, eta, n, v_bleed, velocity_scale=1e3):
        """Build from the textbook form ``F = c [1 + eta sgn(v)] sgn(v) |v|^n``.

        The two forms are the same curve with ``c = c1 c2`` and ``eta = 1 / c2`` (spec section 3).
        Units as in :meth:`from_paper`.
        """
        if not 0 < eta < 1:
            raise ModelError(
                f"textbook damper: eta must lie in (0, 1) (eta = 1/c2 with c2 > 1), got {eta}"
            )
        return cls.from_paper(c * eta, 1.0 / eta, n, v_bleed, velocity_scale)

    def _profile(self, speed):
        """Return ``p(|v|)``: ``|v|^c3`` outside the bleed band, linear inside it."""
        vb = self.v_bleed
        if vb == 0.0:
            return speed**self.c3
        inside = speed < vb
        outside_value = np.power(np.where(inside, vb, speed), self.c3)
        return np.where(inside, vb ** (self.c3 - 1.0) * speed, outside_value)

    def force(self, v):
        """Force at relative velocity ``v`` [m/s]; returns [N]. Eq. (5)."""
        v = np.asarray(v, dtype=float)
        return self.c1 * (1.0 + self.c2 * np.sign(v)) * self._profile(np.abs(v))

    def rebound_compression_ratio(self):
        """Ratio of rebound to compression force at equal speed, ``(1+c2)/(c2-1)`` [-]."""
        return (1.0 + self.c2) / (self.c2 - 1.0)

    def gaussian_linearisation(self, sigma):
        """Return ``(E[dF/dv], E[F])`` for ``v ~ N(0, sigma^2)``: [N s/m], [N].

        ``F = c1 [c2 sgn(v) p(|v|) + p(|v|)]``: the odd part sets the equivalent coefficient
        and the even part the mean force. With ``t_b = v_bleed^2 / (2 sigma^2)``:

        ``E[p'(|v|)] = c3 (2 sigma^2)^((c3-1)/2) Gamma(c3/2, t_b)/sqrt(pi)
        + v_bleed^(c3-1) erf(sqrt(t_b))`` and
        ``E[p(|v|)] = (2 sigma^2)^(c3/2) Gamma((c3+1)/2, t_b)/sqrt(pi)
        + v_bleed^(c3-1) sqrt(2/pi) sigma (1 - exp(-t_b))``.
        """
        return power_law_linearisation(self.c1, self.c2, self.c3, self.v_bleed, sigma)

    def kernel_parameters(self):
        """Return ``(code, parameters)`` for the time-domain kernel."""
        return KERNEL_POWER, np.array([self.c1, self.c2, self.c3, self.v_bleed])


def power_law_linearisation(c1, c2, c3, v_bleed, sigma):
    """:meth:`PowerLawDamper.gaussian_linearisation` elementwise over arrays of laws.

    Parameters
    ----------
    c1, c2, c3, v_bleed : float or ndarray
        The laws' parameters (as :class:`PowerLawDamper`'s, already valid) [N/(m/s)^c3], [-],
        [-], [m/s].
    sigma : float or ndarray
        RMS velocity of each law [m/s]; all five broadcast together.

    Returns
    -------
    (ndarray, ndarray)
        ``E[dF/dv]`` [N s/m] and ``E[F]`` [N].
    """
    return PowerLaws(c1, c2, c3, v_bleed).linearise(sigma)


class PowerLaws:
    """Power laws (arrays of parameters) prepared for :meth:`linearise` at many RMS velocities:
    what does not depend on the velocity (the gamma functions of the exponents, the bleed
    band's slope) computed once, for the iterations of a statistical linearisation.

    Parameters
    ----------
    c1, c2, c3, v_bleed : float or ndarray
        As :func:`power_law_linearisation`'s [N/(m/s)^c3], [-], [-], [m/s].
    """

    def __init__(self, c1, c2, c3, v_bleed):
        from scipy import special

        c1, c2 = np.asarray(c1, dtype=float), np.asarray(c2, dtype=float)
        c3, vb = np.asarray(c3, dtype=float), np.asarray(v_bleed, dtype=float)
        self.c1, self.gain, self.c3 = c1, c1 * c2, c3
        self.bleed = vb > 0.0
        self.any_bleed, self.all_bleed = bool(np.any(self.bleed)), bool(np.all(self.bleed))
        self.bleed_squared = vb**2
        self.slope_exponent, self.mean_exponent = (c3 - 1.0) / 2.0, c3 / 2.0
        # Gamma(a, x) = Gamma(a) Q(a, x): the first factor per law, the second per velocity
        self.slope_order, self.mean_order = c3 / 2.0, (c3 + 1.0) / 2.0
        self.slope_gamma = special.gamma(self.slope_order)
        self.mean_gamma = special.gamma(self.mean_order)
        with np.errstate(divide="ignore", invalid="ignore"):  # 0^(c3-1) of a law without bleed
            self.band = vb ** (c3 - 1.0)
            self.band_mean = self.band * np.sqrt(2.0 / np.pi)

    def linearise(self, sigma):
        """``E[dF/dv]`` [N s/m] and ``E[F]`` [N] of each law at RMS velocity ``sigma`` [m/s]
        (broadcast with the laws' arrays); see :meth:`PowerLawDamper.gaussian_linearisation`.
        """
        from scipy import special

        sigma = np.asarray(sigma, dtype=float)
        # no motion (sigma -> 0, e.g. a flat road): inside the bleed band, E[p'] =
        # v_bleed^(c3-1) and E[p] = 0; below 1e-150 m/s 2 sigma^2 would underflow, so the
        # limit is used there (the usual case, no law still, skips these steps: they change
        # nothing then)
        still = sigma < 1e-150
        any_still = bool(still.any())  # (the method: np.any's wrapper costs as much)
        if any_still:
            sigma = np.where(self.bleed, np.where(still, 1.0, sigma), np.maximum(sigma, 1e-150))
        two_var = 2.0 * sigma**2
        tb = self.bleed_squared / two_var
        slope = (self.c3 * two_var ** self.slope_exponent
                 * (self.slope_gamma * special.gammaincc(self.slope_order, tb)) / _SQRT_PI)
        mean_profile = (two_var ** self.mean_exponent
                        * (self.mean_gamma * special.gammaincc(self.mean_order, tb)) / _SQRT_PI)
        if self.all_bleed:
            slope = slope + self.band * special.erf(np.sqrt(tb))
            mean_profile = mean_profile + self.band_mean * sigma * (-np.expm1(-tb))
        elif self.any_bleed:  # (without bleed these terms are zero and change nothing)
            bleed = self.bleed
            with np.errstate(invalid="ignore"):  # inf * 0 of a law without bleed, not taken
                slope = slope + np.where(bleed, self.band * special.erf(np.sqrt(tb)), 0.0)
                mean_profile = mean_profile + np.where(
                    bleed, self.band_mean * sigma * (-np.expm1(-tb)), 0.0)
        if any_still and self.any_bleed:
            slope = np.where(still & self.bleed, self.band, slope)
            mean_profile = np.where(still & self.bleed, 0.0, mean_profile)
        return self.gain * slope, self.c1 * mean_profile


@dataclass(frozen=True)
class TableDamper:
    """Tabulated force-velocity curve, piecewise-linear between measured points.

    Outside the table the end segments are extended linearly. The point ``(0, 0)`` is added when
    missing, so that the damper exerts no force at rest.

    Parameters
    ----------
    velocities : tuple of float
        Strictly increasing relative velocities [m/s].
    forces : tuple of float
        Non-decreasing forces at those velocities, opposing the motion (``F v >= 0``) [N].
    """

    velocities: tuple
    forces: tuple

    def __post_init__(self):
        v = np.asarray(self.velocities, dtype=float)
        f = np.asarray(self.forces, dtype=float)
        if v.shape != f.shape or v.ndim != 1 or v.size < 2:
            raise ModelError("table damper: velocity and force need the same length, at least 2")
        if 0.0 not in v:
            insert_at = int(np.searchsorted(v, 0.0))
            v, f = np.insert(v, insert_at, 0.0), np.insert(f, insert_at, 0.0)
        if np.any(np.diff(v) <= 0):
            raise ModelError("table damper: velocities must be strictly increasing")
        if np.any(np.diff(f) < 0):
            raise ModelError("table damper: forces must not decrease with velocity")
        if np.any(f * v < 0) or f[v == 0.0][0] != 0.0:
            raise ModelError("table damper: forces must oppose the motion (F v >= 0, F(0) = 0)")
        object.__setattr__(self, "velocities", tuple(float(x) for x in v))
        object.__setattr__(self, "forces", tuple(float(x) for x in f))

    def _segments(self):
        """Slopes [N s/m] and intercepts [N] of the segments, ends extended to infinity."""
        v = np.asarray(self.velocities)
        f = np.asarray(self.forces)
        slope = np.diff(f) / np.diff(v)
        intercept = f[:-1] - slope * v[:-1]
        edges = np.concatenate(([-np.inf], v[1:-1], [np.inf]))
        return edges, slope, intercept

    def force(self, v):
        """Force at relative velocity ``v`` [m/s]; returns [N].

        Each segment is evaluated from its end nearer to ``v = 0`` (``F = f_a + b (v - v_a)``),
        so both terms share the sign of ``v`` and ``F v >= 0`` holds in floating point too.
        """
        v = np.asarray(v, dtype=float)
        nodes = np.asarray(self.velocities)
        values = np.asarray(self.forces)
        edges, slope, _ = self._segments()
        index = np.clip(np.searchsorted(edges, v, side="right") - 1, 0, slope.size - 1)
        anchor = np.where(nodes[index] >= 0.0, index, index + 1)
        return values[anchor] + slope[index] * (v - nodes[anchor])

    def gaussian_linearisation(self, sigma):
        """Return ``(E[dF/dv], E[F])`` for ``v ~ N(0, sigma^2)``: [N s/m], [N].

        Exact for a piecewise-linear curve: ``E[F'] = sum_k b_k P_k`` and
        ``E[F] = sum_k (a_k P_k + b_k sigma (phi(lo_k) - phi(hi_k)))`` over the segments
        ``F = a_k + b_k v`` on ``[lo_k, hi_k)``, with ``P_k`` the segment's probability.
        """
        from scipy import special

        sigma = np.maximum(np.asarray(sigma, dtype=float), 1e-300)[..., None]
        edges, slope, intercept = self._segments()
        standard = edges / sigma
        cdf = special.ndtr(standard)
        pdf = np.exp(-0.5 * np.square(np.where(np.isfinite(standard), standard, 0.0)))
        pdf = np.where(np.isfinite(standard), pdf / np.sqrt(2 * np.pi), 0.0)
        probability = np.diff(cdf, axis=-1)
        first_moment = sigma * -np.diff(pdf, axis=-1)
        c_eq = np.sum(slope * probability, axis=-1)
        mean = np.sum(intercept * probability + slope * first_moment, axis=-1)
        return c_eq, mean

    def kernel_parameters(self):
        """Return ``(code, parameters)``: velocities then forces of the table points."""
        return KERNEL_TABLE, np.concatenate((self.velocities, self.forces))

"""Fitting a damper law to force-velocity bench data by least squares, with confidence
intervals.

The laws are those of :mod:`ridecli.dampers`: eq. (5) ``F = c1 [1 + c2 sgn v] |v|^c3``
(``power``), the same curve in the textbook form ``F = c [1 + eta sgn v] sgn v |v|^n``
(``textbook``), and ``F = c v`` (``linear``). The power laws are fitted in a stated velocity
unit (the paper's mm/s by default, so that c1 reads as the paper's), with their bleed region
(linear below ``v_bleed``, continuous with the power law; spec section 3), exactly as the
vehicle then uses them.

The fit is :func:`scipy.optimize.least_squares` with the analytic Jacobian; the confidence
intervals are the usual linearised ones: covariance ``s^2 (J^T J)^-1`` with
``s^2 = RSS / (n - p)`` and half-width ``t_{1 - alpha/2, n - p}`` standard errors (exact for the
linear law, asymptotic for the others).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ridecli.errors import ConfigError

#: Points a fit needs beyond its number of parameters: with fewer, the residual variance
#: (and so every interval) rests on one or two degrees of freedom.
EXTRA_POINTS = 3

#: Largest velocity exponent the fit may reach [-] (the vehicle config's limit).
EXPONENT_LIMIT = 4.0


def _profile(speed, exponent, bleed):
    """``p(|v|)`` of eq. (5) with the bleed region and its derivative by the exponent:
    ``|v|^c3`` outside ``v_bleed``, ``v_bleed^(c3-1) |v|`` inside (continuous at the edge)."""
    inside = speed < bleed
    base = np.where(inside, bleed, speed)
    logarithm = np.log(np.where(base > 0, base, 1.0))
    outside = np.power(base, exponent)
    profile = np.where(inside, bleed ** (exponent - 1.0) * speed, outside)
    return profile, logarithm * profile


@dataclass(frozen=True)
class FitLaw:
    """A damper law as a model of its parameters.

    Attributes
    ----------
    name : str
        ``power``, ``textbook`` or ``linear`` (the vehicle config's ``law``).
    parameters : tuple of str
        Parameter names, as the vehicle config spells them.
    descriptions : tuple of str
        What each parameter is.
    """

    name: str
    parameters: tuple
    descriptions: tuple

    def units(self, velocity_unit):
        """The unit of each parameter for velocities in ``velocity_unit``."""
        if self.name == "linear":
            return ("N s/m",)
        exponent = "c3" if self.name == "power" else "n"
        return (f"N/({velocity_unit})^{exponent}", "-", "-")

    def model(self, parameters, velocity, bleed):
        """Forces [N] and their Jacobian by the parameters, at ``velocity`` in the fit's unit.

        Parameters
        ----------
        parameters : ndarray (p,)
        velocity : ndarray (n,)
            In the fit's velocity unit.
        bleed : float
            Bleed velocity in that unit.

        Returns
        -------
        force : ndarray (n,)
        jacobian : ndarray (n, p)
        """
        sign = np.sign(velocity)
        if self.name == "linear":
            (c,) = parameters
            return c * velocity, velocity[:, None]
        a, b, exponent = parameters
        profile, slope = _profile(np.abs(velocity), exponent, bleed)
        if self.name == "power":  # eq. (5): F = c1 (1 + c2 s) p
            factor = 1.0 + b * sign
            jacobian = [factor * profile, a * sign * profile, a * factor * slope]
        else:  # textbook: F = c (1 + eta s) s p, with s^2 = 1 wherever p != 0
            factor = (1.0 + b * sign) * sign
            jacobian = [factor * profile, a * profile, a * factor * slope]
        return a * factor * profile, np.stack(jacobian, axis=1)

    def bounds(self):
        """The parameters' admissible box (the laws' validity, spec section 3)."""
        if self.name == "linear":
            return [0.0], [np.inf]
        if self.name == "power":  # c1 > 0, c2 > 1, 0 < c3 <= 4
            return [0.0, 1.0, 0.0], [np.inf, np.inf, EXPONENT_LIMIT]
        return [0.0, 0.0, 0.0], [np.inf, 1.0, EXPONENT_LIMIT]  # c > 0, 0 < eta < 1

    def initial(self, velocity, force, bleed):
        """A starting point from straight lines in log-log axes, one per side with a common
        slope (the exponent), through the points outside the bleed region that oppose the
        motion; rebound level ``c1 (1 + c2)``, compression level ``c1 (c2 - 1)``."""
        if self.name == "linear":
            return np.array([max(np.dot(velocity, force) / np.dot(velocity, velocity), 1e-9)])
        keep = (np.abs(velocity) > bleed) & (force * velocity > 0)
        sides = [keep & (velocity > 0), keep & (velocity < 0)]
        exponent, levels = 0.6, [1.0, 0.2]
        if all(side.sum() >= 2 for side in sides):
            logs = [(np.log(np.abs(velocity[side])), np.log(np.abs(force[side])))
                    for side in sides]
            spread = sum(np.sum((x - x.mean()) ** 2) for x, _ in logs)
            if spread > 0:
                slope = sum(np.dot(x - x.mean(), y - y.mean()) for x, y in logs) / spread
                exponent = float(np.clip(slope, 0.05, 0.95 * EXPONENT_LIMIT))
            levels = [float(np.exp(np.mean(y - exponent * x))) for x, y in logs]
        upper, lower = levels
        asymmetry = (upper + lower) / (upper - lower) if upper > 1.01 * lower else 1.5
        c1 = (upper - lower) / 2 if upper > lower else upper / 2.5
        if self.name == "power":
            return np.array([c1, asymmetry, exponent])
        return np.array([c1 * asymmetry, 1.0 / asymmetry, exponent])  # c = c1 c2, eta = 1/c2


#: The laws a fit knows, by name.
LAWS = {
    "power": FitLaw("power", ("c1", "c2", "c3"), (
        "force coefficient of eq. (5)", "asymmetry of eq. (5), rebound/compression "
        "(1 + c2)/(c2 - 1)", "velocity exponent of eq. (5)")),
    "textbook": FitLaw("textbook", ("c", "eta", "n"), (
        "force coefficient, c = c1 c2", "asymmetry, eta = 1/c2", "velocity exponent")),
    "linear": FitLaw("linear", ("c",), ("damping coefficient",)),
}


@dataclass(frozen=True)
class Fit:
    """A fitted law with its uncertainty.

    Attributes
    ----------
    law : FitLaw
    values, standard_errors, lower, upper : ndarray (p,)
        Estimates, their standard errors and the confidence interval, in the law's units for
        velocities in ``velocity_unit``.
    covariance : ndarray (p, p)
    fitted, residuals : ndarray (n,)
        Forces of the fitted law at the data's velocities and data minus fit [N].
    residual_sd : float
        ``s = sqrt(RSS / (n - p))`` [N].
    degrees_of_freedom : int
    t_quantile : float
        The t quantile of the intervals [-].
    r_squared : float
        ``1 - RSS / sum (F - mean F)^2`` [-].
    at_bound : tuple of str
        Parameters ending on a bound of their box, whose intervals do not hold.
    """

    law: FitLaw
    values: np.ndarray
    standard_errors: np.ndarray
    lower: np.ndarray
    upper: np.ndarray
    covariance: np.ndarray
    fitted: np.ndarray
    residuals: np.ndarray
    residual_sd: float
    degrees_of_freedom: int
    t_quantile: float
    r_squared: float
    at_bound: tuple


def check_data(velocity, force, law, source="data"):
    """Refuse data a fit cannot use, naming what is missing.

    Raises
    ------
    ConfigError
        Fewer points than parameters + :data:`EXTRA_POINTS`; no rebound (v > 0) or no
        compression (v < 0) side for an asymmetric law; forces of the opposite sign
        convention (most points with F v < 0).
    """
    needed = len(LAWS[law].parameters) + EXTRA_POINTS
    if velocity.size < needed:
        raise ConfigError(f"{source}: a {law} law has {len(LAWS[law].parameters)} "
                          f"parameter(s) and needs at least {needed} points, got "
                          f"{velocity.size}")
    sides = {"rebound (velocity > 0)": velocity > 0, "compression (velocity < 0)": velocity < 0}
    for name, side in sides.items():
        if law != "linear" and side.sum() < 2:
            raise ConfigError(f"{source}: column velocity: no {name} side (found "
                              f"{int(side.sum())} point(s), need 2): the {law} law's "
                              "asymmetry needs both sides, velocity positive in extension "
                              "(eq. 5)")
    if not np.any(velocity != 0):
        raise ConfigError(f"{source}: column velocity: every velocity is 0")
    moving = velocity != 0
    if np.mean(force[moving] * velocity[moving] < 0) > 0.5:
        raise ConfigError(f"{source}: column force: most forces have the opposite sign of "
                          "their velocity; eq. (5)'s convention is velocity and force positive "
                          "in extension (rebound), negative in compression")


def fit_law(velocity, force, law="power", velocity_scale=1e3, bleed=1e-3, confidence=0.95,
            source="data"):
    """Least-squares fit of a damper law to bench data, with confidence intervals.

    Parameters
    ----------
    velocity, force : ndarray
        Relative velocity (extension positive) [m/s] and damper force [N].
    law : str
        ``power``, ``textbook`` or ``linear``.
    velocity_scale : float
        Velocity units of the power laws' parameters in 1 m/s (1000: mm/s, the paper's);
        the linear law's coefficient is in N s/m [-].
    bleed : float
        Bleed velocity of the power laws [m/s].
    confidence : float
        Level of the intervals [-].
    source : str
        How errors name the data (its file).

    Returns
    -------
    Fit

    Raises
    ------
    ConfigError
        Data the fit cannot use (:func:`check_data`), or parameters the data do not
        determine.
    """
    from scipy import optimize, stats

    check_data(velocity, force, law, source)
    model = LAWS[law]
    velocity_scale = 1.0 if law == "linear" else velocity_scale  # c in N s/m
    scaled, scaled_bleed = velocity * velocity_scale, bleed * velocity_scale
    lower, upper = model.bounds()
    start = np.clip(model.initial(scaled, force, scaled_bleed),
                    np.nextafter(np.asarray(lower, dtype=float), np.inf),
                    np.nextafter(np.asarray(upper, dtype=float), -np.inf) * (1 - 1e-9))

    def residual(parameters):
        return model.model(parameters, scaled, scaled_bleed)[0] - force

    def jacobian(parameters):
        return model.model(parameters, scaled, scaled_bleed)[1]

    solution = optimize.least_squares(residual, start, jac=jacobian, bounds=(lower, upper),
                                      x_scale="jac", xtol=1e-14, ftol=1e-14, gtol=1e-14,
                                      max_nfev=2000)
    values = solution.x
    fitted, matrix = model.model(values, scaled, scaled_bleed)
    residuals = force - fitted
    dof = velocity.size - values.size
    rss = float(np.dot(residuals, residuals))
    information = matrix.T @ matrix
    if np.linalg.matrix_rank(information) < values.size:
        hint = ("; a symmetric curve (rebound force equal to compression force) has no "
                "finite c2: fit --law textbook or linear" if law == "power" else "")
        raise ConfigError(f"{source}: the data do not determine the {law} law's parameters "
                          f"({', '.join(model.parameters)}): give velocities over a wider "
                          f"range{hint}")
    covariance = rss / dof * np.linalg.inv(information)
    errors = np.sqrt(np.diag(covariance))
    t_quantile = float(stats.t.ppf(0.5 + confidence / 2, dof))
    total = float(np.sum((force - force.mean()) ** 2))
    span = np.asarray(upper, dtype=float) - np.asarray(lower, dtype=float)
    at_bound = tuple(name for name, value, low, high, width in zip(
        model.parameters, values, lower, upper, span, strict=True)
        if min(value - low, high - value) <= 1e-6 * min(width, max(abs(value), 1.0)))
    return Fit(law=model, values=values, standard_errors=errors,
               lower=values - t_quantile * errors, upper=values + t_quantile * errors,
               covariance=covariance, fitted=fitted, residuals=residuals,
               residual_sd=float(np.sqrt(rss / dof)), degrees_of_freedom=dof,
               t_quantile=t_quantile, r_squared=1.0 - rss / total if total > 0 else 1.0,
               at_bound=at_bound)


def confidence_band(fit, velocity, velocity_scale=1e3, bleed=1e-3):
    """The fitted curve at ``velocity`` and its pointwise confidence band (the delta method:
    ``var F(v) = g^T C g``, ``g`` the law's gradient by its parameters, ``C`` their covariance).

    Parameters
    ----------
    fit : Fit
    velocity : ndarray
        [m/s]
    velocity_scale, bleed : float
        As given to :func:`fit_law` [-], [m/s].

    Returns
    -------
    force, lower, upper : ndarray
        [N]
    """
    velocity_scale = 1.0 if fit.law.name == "linear" else velocity_scale  # as fit_law's
    force, gradient = fit.law.model(fit.values, np.asarray(velocity) * velocity_scale,
                                    bleed * velocity_scale)
    half = fit.t_quantile * np.sqrt(np.einsum("ij,jk,ik->i", gradient, fit.covariance,
                                              gradient))
    return force, force - half, force + half

"""The Python API of a vehicle's analyses: ``frf``, ``modes``, ``damper_fit``, ``damper_plot``
(re-exported by :mod:`ridecli.api`)."""

from __future__ import annotations

from ridecli import studies
from ridecli.api_setup import (
    _overrides,
    _setup,
)


def frf(vehicle=None, road=None, design=(), speed=None, damping=None, frequencies=None,
        overrides=()):
    """``ride frf``: transfer functions from the road (per metre of elevation under the front
    wheel, the rear delayed) to the seat acceleration (unweighted and Wk-weighted), each
    suspension's working space and each tyre's dynamic load, with the response PSDs at
    ``speed`` on ``road``, for the original and each compared design.

    Parameters
    ----------
    vehicle, road : path, mapping, loaded config or None
        As :func:`simulate`'s.
    design : path, mapping or sequence of them
        Compared designs (``--design``), e.g. a ``best-pso.yaml``; a file is labelled by its
        stem.
    speed : float, optional
        [km/h]; default 60.
    damping : {"equivalent", "nonlinear"}, optional
        The links' linear coefficients (default) or the nonlinear dampers linearised by
        statlin at ``speed`` on ``road``.
    frequencies : str or (float, float, int), optional
        ``"LOW:HIGH:POINTS"`` or ``(low, high, points)``: the log-spaced grid [Hz]; default
        0.1-80 Hz, 200 points.

    Returns
    -------
    FrequencyResponseResult
    """
    from pathlib import Path

    from ridecli.studies import frequency_response as study

    designs = [design] if isinstance(design, str | Path | dict) else list(design)
    if frequencies is not None:
        text = frequencies if isinstance(frequencies, str) else ":".join(map(str, frequencies))
        frequencies = study.parse_frequencies(text, "frequencies")
    setup = _setup("frf", {"vehicle": vehicle, "road": road, "run": None},
                   dict(speed=speed, damping=damping), overrides,
                   run_defaults=study.FRF_DEFAULTS)
    return study.frequency_response(setup, designs, frequencies)


def modes(vehicle=None, road=None, damping=None, speed=None, overrides=()):
    """``ride modes``: the undamped and damped natural modes of a vehicle.

    Parameters
    ----------
    vehicle, road : path, mapping, loaded config or None
        None: the built-in paper truck and class C road (the road matters to ``nonlinear``).
    damping : {"equivalent", "nonlinear"}, optional
        The links' damping coefficients (default), or statistical linearisation's at
        ``speed`` on the road.
    speed : float, optional
        Speed of the linearisation [km/h]; default 60.
    overrides : sequence of str
        ``dotted.path=value`` of the vehicle, road or run config.

    Returns
    -------
    ModesResult
    """
    from ridecli.studies import modes as study

    setup = _setup("modes", {"vehicle": vehicle, "road": road, "run": None},
                   dict(damping=damping, speed=speed), overrides,
                   run_defaults=study.RUN_DEFAULTS)
    return study.modes(setup)


def damper_fit(bench, law="power", velocity_unit="mm/s", v_bleed=None):
    """``ride damper fit``: a damper law fitted to force-velocity bench data by least squares,
    with 95 % confidence intervals from the Jacobian.

    Parameters
    ----------
    bench : path
        CSV with columns ``velocity [<unit>]`` and ``force [<unit>]``, velocity and force
        positive in extension (eq. 5's convention).
    law : {"power", "textbook", "linear"}
        Eq. (5) (c1, c2, c3), its textbook form (c, eta, n) or ``F = c v``.
    velocity_unit : {"mm/s", "m/s"}
        The unit the power laws' parameters are for.
    v_bleed : float, optional
        Bleed velocity in ``velocity_unit``; default 1 mm/s.

    Returns
    -------
    DamperFitResult
        ``parameters`` (value, standard error, interval), ``damper`` (the vehicle config's
        ``damper`` entry), ``rows`` (each point with its fitted force).
    """
    from ridecli.studies import damper as study

    return study.damper_fit(bench, law, velocity_unit, v_bleed)


def damper_plot(vehicle=None, max_velocity=None, overrides=()):
    """``ride damper plot``: every damper link's force-velocity law of a vehicle.

    Parameters
    ----------
    vehicle : path, mapping, loaded config or None
    max_velocity : float, optional
        Half-width of the velocity range [m/s]; default 1.

    Returns
    -------
    DamperPlotResult
        ``rows`` the force table (``link``, ``velocity`` [m/s], ``force`` [N]), ``dampers``
        each link's law, linear coefficient, bleed velocity and rebound/compression ratio.
    """
    from ridecli.studies import damper as study

    setup = studies.load_setup(vehicle, None, None, _overrides(overrides), study="damper plot")
    return study.damper_plot(setup, max_velocity)

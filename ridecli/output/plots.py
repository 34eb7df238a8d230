"""Figures of the result documents, one function per figure, each returning PNG bytes.

Built on :class:`matplotlib.figure.Figure` with the Agg canvas: no pyplot state, no display
needed, safe in batch scripts. The caller writes the bytes (atomically, ``io.atomic_write``).
matplotlib is imported by the first figure drawn, so that importing this module costs nothing.
"""

from __future__ import annotations

import io

import numpy as np

#: Resolution of every figure [dots per inch].
DPI = 120

#: Line styles of the damper models in the comparison figures.
_MODEL_STYLE = {
    "nonlinear": {"color": "C3", "marker": "o"},
    "equivalent": {"color": "C0", "marker": "s"},
    "equivalent-exact": {"color": "C0", "marker": "", "linestyle": "--"},
    "equivalent-eq8": {"color": "C2", "marker": "^"},
    "statlin": {"color": "C1", "marker": "d", "linestyle": ":"},
}


def _figure(**options):
    """A new :class:`matplotlib.figure.Figure` (no pyplot); ``options`` as its constructor's."""
    from matplotlib.figure import Figure

    return Figure(**options)


def png(figure):
    """PNG bytes of a figure."""
    buffer = io.BytesIO()
    figure.savefig(buffer, format="png", dpi=DPI, bbox_inches="tight")
    return buffer.getvalue()


def prepare():
    """Import matplotlib's figure and Agg canvas now (about 0.3 s), e.g. while a study waits,
    instead of with the first figure drawn."""
    import matplotlib.backends.backend_agg  # noqa: F401
    import matplotlib.figure  # noqa: F401


def aw_against_speed_figure(result):
    """Seat aw of each damper model against speed, +-1 SE (the paper's Figure 7).

    Parameters
    ----------
    result : ComparisonResult
        Its reference rows (model ``reference``) are overlaid when present.
    """
    figure = _figure(figsize=(7.0, 4.5))
    axes = figure.add_subplot()
    for model, style in _MODEL_STYLE.items():
        rows = [row for row in result.rows if row["model"] == model]
        speed = [row["speed_kmh"] for row in rows]
        value = [row["aw_seat"] for row in rows]
        error = [row.get("aw_seat_se") or 0.0 for row in rows]
        axes.errorbar(speed, value, yerr=error, capsize=3, label=model, **style)
    reference = [row for row in result.rows if row["model"] == "reference"]
    if reference:
        axes.plot([row["speed_kmh"] for row in reference], [row["aw_seat"] for row in reference],
                  "kx", markersize=9, label=f"reference ({result.reference_file})")
    axes.set_xlabel("speed [km/h]")
    axes.set_ylabel("aw_seat [m/s$^2$] (paper weighting, eqs. 15-17)")
    axes.set_title(f"seat comfort by damper model, {result.realisations} realisation(s), "
                   "±1 SE")
    axes.grid(True, alpha=0.3)
    axes.legend(fontsize=8)
    return figure


def aw_against_speed(result):
    """PNG bytes of :func:`aw_against_speed_figure`."""
    return png(aw_against_speed_figure(result))


#: Responses :func:`responses_figure` draws, those a vehicle has.
_RESPONSES = ("aw_seat", "aw_seat_wk", "sws_front", "sws_rear", "dtl_front", "dtl_rear")


def responses_figure(result):
    """Each main response of a ``simulate`` result against speed, +-1 SE.

    Parameters
    ----------
    result : SimulationResult
    """
    keys = [key for key in _RESPONSES if key in result.units]
    figure = _figure(figsize=(4.0 * len(keys), 3.5), layout="constrained")
    speed = [row["speed_kmh"] for row in result.rows]
    for index, key in enumerate(keys):
        axes = figure.add_subplot(1, len(keys), index + 1)
        error = [row.get(f"{key}_se") or 0.0 for row in result.rows]
        axes.errorbar(speed, [row[key] for row in result.rows], yerr=error, capsize=3,
                      marker="o")
        axes.set_xlabel("speed [km/h]")
        axes.set_ylabel(f"{key} [{result.units[key]}]".replace("^2", "$^2$"))
        axes.grid(True, alpha=0.3)
    figure.suptitle(f"ride simulate: {result.method} method, {result.damping} damping")
    return figure


def damper_curves(dampers, velocity_limit):
    """Force-velocity curve of each nonlinear damper with its linear equivalents.

    Parameters
    ----------
    dampers : list of dict
        ``name``, ``law`` (an object with ``force(v)`` [N] and ``v_bleed`` [m/s]) and
        ``lines``: label -> coefficient [N s/m] (a list is drawn as a band of lines).
    velocity_limit : float
        Half-width of the velocity axis [m/s].
    """
    figure = _figure(figsize=(6.0 * len(dampers), 4.5))
    velocity = np.linspace(-velocity_limit, velocity_limit, 801)
    for index, damper in enumerate(dampers):
        axes = figure.add_subplot(1, len(dampers), index + 1)
        law = damper["law"]
        axes.plot(velocity, law.force(velocity) / 1e3, "k", linewidth=2, label="eq. (5) curve")
        for number, (label, coefficient) in enumerate(damper["lines"].items()):
            for k, c in enumerate(np.atleast_1d(coefficient)):
                axes.plot(velocity, c * velocity / 1e3, color=f"C{number}",
                          linewidth=1, alpha=1.0 if k == 0 else 0.5,
                          label=label if k == 0 else None)
        bleed = getattr(law, "v_bleed", 0.0)
        axes.set_xlabel("relative velocity v [m/s] (extension positive)")
        axes.set_ylabel("damper force F [kN]")
        axes.set_title(damper["name"])
        axes.grid(True, alpha=0.3)
        axes.legend(fontsize=8, loc="upper left")
        if bleed > 0:
            inset = axes.inset_axes([0.62, 0.08, 0.35, 0.35])
            close = np.linspace(-5 * bleed, 5 * bleed, 401)
            inset.plot(close * 1e3, law.force(close), "k")
            inset.axvspan(-bleed * 1e3, bleed * 1e3, color="0.85")
            inset.set_title(f"bleed region |v| < {bleed * 1e3:g} mm/s", fontsize=7)
            inset.set_xlabel("v [mm/s]", fontsize=7)
            inset.set_ylabel("F [N]", fontsize=7)
            inset.tick_params(labelsize=6)
    return png(figure)


def equivalent_coefficient(curves, amplitude, frequency):
    """Eq. (8) coefficient of each damper against stroke amplitude at one frequency.

    Parameters
    ----------
    curves : list of dict
        ``name``, ``amplitude`` (ndarray [m]), ``c_e`` (ndarray [N s/m]) and ``table``
        (the link's linear coefficient [N s/m]).
    amplitude : float
        The stated stroke amplitude, marked [m].
    frequency : float
        The stroke frequency [Hz].
    """
    figure = _figure(figsize=(7.0, 4.5))
    axes = figure.add_subplot()
    for number, curve in enumerate(curves):
        color = f"C{number}"
        axes.loglog(curve["amplitude"] * 1e3, curve["c_e"] / 1e3, color=color,
                    label=f"{curve['name']}: eq. (8)")
        axes.axhline(curve["table"] / 1e3, color=color, linestyle="--", linewidth=1,
                     label=f"{curve['name']}: linear coefficient")
        marked = np.interp(np.log(amplitude), np.log(curve["amplitude"]), curve["c_e"])
        axes.plot(amplitude * 1e3, marked / 1e3, "o", color=color)
    axes.axvline(amplitude * 1e3, color="0.5", linewidth=0.8)
    axes.set_xlabel("stroke amplitude X [mm]")
    axes.set_ylabel("equivalent coefficient $c_e$ [kN s/m]")
    axes.set_title(f"eq. (8) at {frequency:g} Hz; marked: the stated stroke {amplitude * 1e3:g} mm")
    _plain_log_ticks(axes)
    axes.grid(True, which="both", alpha=0.3)
    axes.legend(fontsize=8)
    return png(figure)


def _plain_log_ticks(axes):
    """Log axes labelled in plain numbers at 1, 2, 3 and 5 times each power of ten, the other
    minor ticks unlabelled (labelling every minor tick made them overlap)."""
    from matplotlib.ticker import FormatStrFormatter, LogLocator, NullFormatter

    for axis in (axes.xaxis, axes.yaxis):
        axis.set_major_locator(LogLocator(base=10.0, subs=(1.0, 2.0, 3.0, 5.0)))
        axis.set_major_formatter(FormatStrFormatter("%g"))
        axis.set_minor_locator(LogLocator(base=10.0, subs=(4.0, 6.0, 7.0, 8.0, 9.0)))
        axis.set_minor_formatter(NullFormatter())


def convergence_figure(run):
    """Best objective against model evaluations for every algorithm (the paper's Figure 9),
    as steps: at equal budgets the algorithms compare at equal numbers of evaluations, which
    their iterations (of different sizes) are not.

    Parameters
    ----------
    run : OptimiseResult
        Its ``convergence`` records are plotted (best feasible objective where one was seen,
        dashed best-by-Deb's-rules before that).
    """
    figure = _figure(figsize=(7.0, 4.5))
    axes = figure.add_subplot()
    labels = list(dict.fromkeys(row["algorithm"] for row in run.convergence))
    for number, label in enumerate(labels):
        rows = [row for row in run.convergence if row["algorithm"] == label]
        nfev = np.array([row["nfev"] for row in rows])
        feasible = np.array([np.nan if row["best_feasible"] is None else row["best_feasible"]
                             for row in rows], dtype=float)
        best = np.array([row["best"] for row in rows], dtype=float)
        axes.step(nfev, feasible, where="post", color=f"C{number}",
                  label=f"{label} (best feasible)")
        before = np.isnan(feasible)
        if before.any():
            axes.step(nfev[before], best[before], where="post", color=f"C{number}",
                      linestyle="--", label=f"{label} (infeasible, least violation)")
    axes.axhline(run.original["objective"], color="0.4", linewidth=0.8, linestyle=":",
                 label="original design")
    axes.set_xlim(0, run.budget)
    axes.set_xlabel("model evaluations")
    axes.set_ylabel(f"objective f, eq. (22) [{run.units['objective']}]")
    axes.set_title(f"convergence at a budget of {run.budget} evaluations "
                   f"({run.objective['method']})")
    axes.grid(True, which="both", alpha=0.3)
    axes.legend(fontsize=8)
    return figure


def history_figure(result):
    """Best objective against model evaluations of one algorithm's run, as steps.

    Parameters
    ----------
    result : OptimisationResult
    """
    figure = _figure(figsize=(7.0, 4.5))
    axes = figure.add_subplot()
    nfev = [entry["nfev"] for entry in result.history]
    for key, style in (("best", "--"), ("best_feasible", "-")):
        values = [np.nan if entry[key] is None else entry[key] for entry in result.history]
        axes.step(nfev, values, where="post", linestyle=style, label=key.replace("_", " "))
    axes.set_xlim(0, result.nfev)
    axes.set_xlabel("model evaluations")
    axes.set_ylabel("objective f, eq. (22)")
    axes.set_title(f"{result.label}: {result.nfev} evaluations, {result.message}", fontsize=9)
    axes.grid(True, which="both", alpha=0.3)
    axes.legend(fontsize=8)
    return figure


def convergence(run):
    """PNG bytes of :func:`convergence_figure`."""
    return png(convergence_figure(run))


def f_against_speed_figure(result):
    """f1..f5 of each design against speed, +-1 SE (the paper's Figure 10), and the seat
    acceleration PSD of each design at one speed.

    Parameters
    ----------
    result : SweepResult
    """
    figure = _figure(figsize=(13.0, 7.5), layout="constrained")
    terms = list(dict.fromkeys((row["term"], row["response"], row["unit"])
                               for row in result.table4 if row["row"] != "Fall ratio (%)"))
    styles = _design_styles(result.designs)
    for index, (term, response, unit) in enumerate(terms):
        axes = figure.add_subplot(2, 3, index + 1)
        for label in result.designs:
            rows = [row for row in result.table4 if row["term"] == term and row["row"] == label]
            axes.errorbar([row["speed_kmh"] for row in rows], [row["value"] for row in rows],
                          yerr=[row["standard_error"] or 0.0 for row in rows], capsize=3,
                          label=label, **styles[label])
        axes.set_xlabel("speed [km/h]")
        axes.set_ylabel(f"{term} {response} [{unit}]".replace("^2", "$^2$"))
        axes.grid(True, alpha=0.3)
        axes.legend(fontsize=8)
    axes = figure.add_subplot(2, 3, 6)
    frequency = np.array([record["frequency"] for record in result.psd])
    keep = (frequency > 0.3) & (frequency <= 80)  # the weighting's band, 0.5-80 Hz
    for label, key in zip(result.designs, result.designs_keys(), strict=True):
        values = np.array([record[key] for record in result.psd])
        axes.loglog(frequency[keep], values[keep], color=styles[label]["color"], label=label)
    axes.set_xlabel("frequency [Hz]")
    axes.set_ylabel("seat acceleration PSD [(m/s$^2$)$^2$/Hz]")
    axes.set_title(f"at {result.psd_speed_kmh:g} km/h", fontsize=9)
    axes.grid(True, which="both", alpha=0.3)
    axes.legend(fontsize=8)
    figure.suptitle(f"ride sweep: {result.method} method, {result.realisations} "
                    "realisation(s), ±1 SE")
    return figure


def _design_styles(labels):
    """Colour and marker of each design of a sweep: the original red circles, the one
    optimised design blue squares, further designs the next colours."""
    colours = ["C3", "C0", "C2", "C1", "C4", "C5", "C6", "C8", "C9", "C7"]
    markers = "osD^vP*Xhp"
    return {label: {"color": colours[k % len(colours)], "marker": markers[k % len(markers)]}
            for k, label in enumerate(labels)}


def f_against_speed(result):
    """PNG bytes of :func:`f_against_speed_figure`."""
    return png(f_against_speed_figure(result))


def road_figure(distance, elevation, wavenumber, measured, line, model, label):
    """A road profile and its spatial PSD against the ISO 8608 line (the paper's Figure 4).

    Parameters
    ----------
    distance, elevation : ndarray
        The profile shown [m], [m].
    wavenumber : ndarray
        Spatial frequency n [cycles/m].
    measured, line, model : ndarray
        Welch PSD of the whole profile, the ISO 8608 line and the road model's PSD, Gq(n)
        [m^3].
    label : str
        E.g. ``ISO 8608 class C``.
    """
    figure = _figure(figsize=(12.0, 4.2), layout="constrained")
    axes = figure.add_subplot(1, 2, 1)
    axes.plot(distance, elevation * 1e3, color="C0", linewidth=0.8)
    axes.set_xlabel("distance [m]")
    axes.set_ylabel("elevation [mm]")
    axes.set_title("road profile (realisation 0)", fontsize=9)
    axes.grid(True, alpha=0.3)
    axes = figure.add_subplot(1, 2, 2)
    keep = wavenumber > 0
    axes.loglog(wavenumber[keep], measured[keep], color="C0", label="profile (Welch)")
    axes.loglog(wavenumber[keep], model[keep], color="C1", label="road model (eq. 3)")
    axes.loglog(wavenumber[keep], line[keep], "k--", label=label)
    axes.set_xlabel("spatial frequency n [cycles/m]")
    axes.set_ylabel("displacement PSD Gq(n) [m$^3$]")
    axes.grid(True, which="both", alpha=0.3)
    axes.legend(fontsize=8)
    return png(figure)

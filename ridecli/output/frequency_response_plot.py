"""The figure of ``ride frf``, in the style of :mod:`ridecli.output.plots` (a
:class:`matplotlib.figure.Figure` without pyplot, matplotlib imported by the first figure)."""

from __future__ import annotations

import numpy as np

from ridecli.output.plots import _figure

#: Panel titles of the responses (a tyre or suspension by its name after the prefix).
_TITLES = {"seat_acceleration": "seat acceleration",
           "seat_acceleration_wk": "seat acceleration, Wk-weighted"}


def _title(response):
    """A response's panel title: ``sws_front`` -> ``working space front``."""
    if response in _TITLES:
        return _TITLES[response]
    if response.startswith("sws_"):
        return f"working space {response[4:]}"
    return f"tyre load {response[len('tyre_load_'):]}"


def _wrapped(phase):
    """A wrapped phase [deg] with NaN at its jumps of +-360, so a line does not cross the
    panel there."""
    phase = np.asarray(phase, dtype=float)
    jumps = np.flatnonzero(np.abs(np.diff(phase)) > 180.0)
    return np.insert(phase, jumps + 1, np.nan), jumps + 1


def frequency_response_figure(result):
    """A row per response: gain (log-log), phase and the response PSD at the result's speed
    and road (log-log), every design overlaid.

    Parameters
    ----------
    result : FrequencyResponseResult
    """
    responses = result.responses
    figure = _figure(figsize=(13.0, 2.6 * len(responses) + 0.6), layout="constrained")
    panels = figure.subplots(len(responses), 3, sharex=True, squeeze=False)
    for number, label in enumerate(result.designs):
        rows = [row for row in result.rows if row["design"] == label]
        frequency = np.array([row["frequency"] for row in rows])
        style = {"color": f"C{number}", "linewidth": 1.2, "label": label}
        for line, response in enumerate(responses):
            gain, phase, psd = panels[line]
            gain.loglog(frequency, [row[f"{response}_gain"] for row in rows], **style)
            shown, jumps = _wrapped([row[f"{response}_phase"] for row in rows])
            phase.semilogx(np.insert(frequency, jumps, np.nan), shown, **style)
            psd.loglog(frequency, [row[f"{response}_psd"] for row in rows], **style)
    for line, response in enumerate(responses):
        gain, phase, psd = panels[line]
        title = _title(response)
        gain.set_ylabel(f"gain [{result.units[response + '_gain']}]", fontsize=8)
        phase.set_ylabel("phase [deg]", fontsize=8)
        phase.set_ylim(-180, 180)
        phase.set_yticks([-180, -90, 0, 90, 180])
        psd.set_ylabel(f"PSD [{result.units[response + '_psd']}]", fontsize=8)
        for axes, what in ((gain, "gain"), (phase, "phase"), (psd, "PSD")):
            axes.set_title(f"{title}: {what}", fontsize=9)
            axes.grid(True, which="both", alpha=0.3)
            axes.tick_params(labelsize=7)
    for axes in panels[-1]:
        axes.set_xlabel("frequency [Hz]", fontsize=8)
    panels[0][0].legend(fontsize=7)
    figure.suptitle(f"ride frf at {result.speed_kmh:g} km/h, {result.method} "
                    f"({result.damping} damping): gain per metre of road under the front "
                    "wheel (rear delayed); PSD on this road", fontsize=10)
    return figure

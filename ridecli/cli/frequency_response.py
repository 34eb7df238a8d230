"""The terminal table of ``ride frf``: per design and response, its RMS over all frequencies
and over the grid, and its peak gain."""

from __future__ import annotations

from ridecli.cli import render


def summary_columns():
    """Columns of the summary records of a
    :class:`~ridecli.studies.frequency_response.FrequencyResponseResult`."""
    return [render.Column("design", lambda row: row["design"], text=True),
            render.Column("response", lambda row: row["response"], text=True),
            render.Column("unit", lambda row: row["unit"], text=True),
            render.Column("RMS\n[unit]", lambda row: render.value_text(row["rms"])),
            render.Column("in grid\n[unit]", lambda row: render.value_text(row["rms_in_grid"])),
            # every gain is its response per metre of road: (m/s^2)/m, m/m, N/m
            render.Column("peak gain\n[unit/m]", lambda row: render.value_text(row["peak_gain"])),
            render.Column("at\n[Hz]", lambda row: render.value_text(row["peak_frequency"],
                                                                   digits=3))]


def title(result, vehicle_name):
    """The table's title: vehicle, speed, method and what the gains are per."""
    return (f"ride frf: {vehicle_name or 'vehicle'} at {result.speed_kmh:g} km/h, method "
            f"{result.method} ({result.damping} damping); RMS over all frequencies and over the "
            f"grid, peak gain per metre of road under the front wheel (rear delayed)")

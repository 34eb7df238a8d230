"""The terminal tables of ``ride modes``."""

from __future__ import annotations

from ridecli.cli import render
from ridecli.studies.results import snake


def _number(key, digits=4):
    """A numeric cell of ``key`` (``-`` when missing)."""
    return lambda row: render.value_text(row.get(key), digits=digits)


def mode_columns(result):
    """Mode, name, undamped and damped frequency, damping ratio, each body's energy share."""
    columns = [render.Column("mode", lambda row: str(row["mode"])),
               render.Column("name", lambda row: row["name"], text=True),
               render.Column("frequency\n[Hz]", _number("frequency")),
               render.Column("damped\n[Hz]", _number("damped_frequency")),
               render.Column("damping\nratio [-]", _number("damping_ratio", 3))]
    for body in result.bodies:
        key = f"energy_{snake(body['body'])}"
        columns.append(render.Column(f"{body['body']}\n[-]",
                                     lambda row, key=key: f"{row[key]:.2f}"))
    return columns


def overdamped_columns():
    """The overdamped modes: number, name, decay rate."""
    return [render.Column("mode", lambda row: str(row["mode"])),
            render.Column("name", lambda row: row["name"], text=True),
            render.Column("decay rate\n[1/s]", _number("decay_rate"))]


def show(console, result, vehicle_name):
    """The modes table (and, when there are any, the overdamped modes)."""
    where = f" at {result.speed_kmh:g} km/h" if result.speed_kmh is not None else ""
    render.show(console, f"ride modes: {vehicle_name}, damping {result.damping}{where}; "
                "undamped modes, the damped mode each becomes, kinetic energy share per body",
                mode_columns(result), result.rows, index=2)
    overdamped = [mode for mode in result.damped_modes if mode["kind"] == "overdamped"]
    if overdamped:
        console.print()
        render.show(console, "overdamped modes (real eigenvalues, no frequency)",
                    overdamped_columns(), overdamped, index=2)

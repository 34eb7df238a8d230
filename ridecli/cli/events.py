"""The shock table of ``ride simulate`` (an event road, or ``--save-histories``): ISO
2631-1:1997 clause 6.3's measures, the peaks and the tyres' lift-off per speed and road."""

from __future__ import annotations

from ridecli.cli.render import Column, value_text

#: Columns of the shock table, before the peak travel of each suspension.
SHOCK_KEYS = ("speed_kmh", "realisation", "mtvv", "vdv", "mtvv_ratio", "vdv_ratio",
              "peak_seat_acceleration")


def _flag(row, key):
    """A ratio, marked ``*`` where it exceeds its clause 6.3.3 limit."""
    return value_text(row[key], digits=3) + (" *" if row[f"{key}_exceeded"] else "")


def shock_columns(result):
    """Speed, road, MTVV, VDV, their ratios (marked beyond 1.5 and 1.75), peaks, lift-off."""
    from ridecli.studies.results import shock_units

    units = shock_units(result.shocks)
    columns = []
    keys = [*SHOCK_KEYS, *(key for key in units if key.startswith("peak_travel_"))]
    for key in keys:
        name = {"speed_kmh": "speed", "realisation": "road",
                "peak_seat_acceleration": "peak seat"}.get(key, key.replace("_", " "))
        header = name if units[key] is None else f"{name}\n[{units[key]}]"
        if key in ("mtvv_ratio", "vdv_ratio"):
            columns.append(Column(header, lambda row, key=key: _flag(row, key)))
        elif key == "realisation":
            columns.append(Column(header, lambda row: str(row["realisation"])))
        else:
            columns.append(Column(header, lambda row, key=key: value_text(row[key])))
    columns.append(Column("tyre lifts\noff", lambda row: (
        f"yes, {row['lift_off_time']:.3g} s" if row["lift_off"] else "no"), text=True))
    return columns

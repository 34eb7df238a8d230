"""Damper bench data: a force-velocity CSV with ``name [unit]`` headers, read into SI units.

The columns ``velocity [<unit>]`` and ``force [<unit>]`` are required (any others are
ignored), the unit of each is given by its header and converted here, once: the file's
boundary, like a config's. Lines starting with ``#`` are comments. The sign convention is that
of eq. (5) (spec section 3): velocity positive in extension (rebound), the damper force then
positive; compression has negative velocity and force.
"""

from __future__ import annotations

import csv
import io
import math
import re

import numpy as np

from ridecli.errors import ConfigError
from ridecli.reading import excerpt, read_text

#: Velocity units a bench file may use: name -> metres per second in one unit.
VELOCITY_UNITS = {"m/s": 1.0, "mm/s": 1e-3, "cm/s": 1e-2, "in/s": 0.0254}
#: Force units a bench file may use: name -> newtons in one unit (lbf: 0.45359237 kg x g_n).
FORCE_UNITS = {"N": 1.0, "kN": 1e3, "daN": 10.0, "lbf": 4.4482216152605}
#: The quantities a bench file must have, each with its units.
COLUMNS = {"velocity": VELOCITY_UNITS, "force": FORCE_UNITS}

_HEADER = re.compile(r"^\s*([A-Za-z_][A-Za-z0-9_ ]*?)\s*\[([^\]]*)\]\s*$")


def _columns(header, path):
    """The index and SI factor of each required column of the header row."""
    found = {}
    for index, cell in enumerate(header):
        match = _HEADER.match(cell)
        name = match.group(1).lower() if match else cell.strip().lower()
        if name not in COLUMNS:
            continue
        if name in found:
            raise ConfigError(f"{path}: header: column {name!r} appears twice")
        units = COLUMNS[name]
        unit = match.group(2).strip() if match else None
        if unit not in units:
            raise ConfigError(f"{path}: header: column {excerpt(cell.strip())}: expected the "
                              f"unit in brackets, one of {', '.join(units)} (e.g. "
                              f"'{name} [{next(iter(units))}]'), got "
                              f"{'none' if unit is None else excerpt(unit)}")
        found[name] = (index, units[unit])
    missing = [name for name in COLUMNS if name not in found]
    if missing:
        raise ConfigError(f"{path}: header: expected columns 'velocity [<unit>]' and "
                          f"'force [<unit>]', missing {' and '.join(missing)} (header "
                          f"{excerpt(','.join(header))})")
    return found


def read_force_velocity(path):
    """Read bench data: force against velocity.

    Parameters
    ----------
    path : path-like
        CSV with a header naming ``velocity [<unit>]`` and ``force [<unit>]``
        (:data:`VELOCITY_UNITS`, :data:`FORCE_UNITS`).

    Returns
    -------
    velocity, force : ndarray
        In file order [m/s], [N].

    Raises
    ------
    ConfigError
        One line naming the file and the header, or the row and the column: missing columns,
        unknown units, a cell that is not a finite number, no data rows.
    """
    text = read_text(path, "damper bench data")
    lines = [(number, line) for number, line in enumerate(text.splitlines(), start=1)
             if line.strip() and not line.lstrip().startswith("#")]
    if not lines:
        raise ConfigError(f"{path}: empty; expected a header 'velocity [m/s],force [N]' and "
                          "data rows")
    try:
        rows = list(csv.reader(io.StringIO("\n".join(line for _, line in lines))))
    except csv.Error as error:
        raise ConfigError(f"{path}: malformed CSV ({error})") from None
    columns = _columns([cell.strip() for cell in rows[0]], path)
    velocity, force = [], []
    for (number, _), row in zip(lines[1:], rows[1:], strict=True):
        values = {}
        for name, (index, factor) in columns.items():
            cell = row[index].strip() if index < len(row) else ""
            try:
                value = float(cell)
            except ValueError:
                value = math.nan
            if not math.isfinite(value):
                raise ConfigError(f"{path}: row {number}: column {name}: expected a finite "
                                  f"number, got {excerpt(cell)}")
            values[name] = value * factor
        velocity.append(values["velocity"])
        force.append(values["force"])
    if not velocity:
        raise ConfigError(f"{path}: no data rows after the header")
    return np.asarray(velocity), np.asarray(force)

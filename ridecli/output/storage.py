"""Atomic file output and provenance."""

from __future__ import annotations

import csv
import hashlib
import io
import json
import math
import os
import tempfile
import zipfile
from pathlib import Path

import numpy as np

from ridecli import __version__
from ridecli.errors import ConfigError, RideError
from ridecli.reading import MIB, excerpt, read_bytes, read_text


def atomic_write(path, data):
    """Write text or bytes to ``path`` atomically: a temporary file, then a rename.

    A reader sees either the old file or the complete new one, never a partial one.
    """
    path = Path(path)
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        mode = "wb" if isinstance(data, bytes) else "w"
        handle, temporary = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.",
                                             suffix=".tmp")
        try:
            with os.fdopen(handle, mode) as stream:
                write_synced(stream, data)
            os.chmod(temporary, file_mode())  # mkstemp creates 0600; give the usual mode
            os.replace(temporary, path)
        except BaseException:
            Path(temporary).unlink(missing_ok=True)
            raise
    except OSError as error:
        raise RideError(f"{path}: cannot write ({error.strerror})") from None


def write_synced(stream, data):
    """Write ``data`` to an open file and force it to the disk."""
    stream.write(data)
    stream.flush()
    os.fsync(stream.fileno())


def file_mode():
    """The mode a new file gets under the process's file-creation mask (``0o666 & ~umask``)."""
    mask = os.umask(0)
    os.umask(mask)
    return 0o666 & ~mask


def remove_temporaries(folder):
    """Remove the hidden temporaries (``.<name>.<random>.tmp``) that an :func:`atomic_write`
    killed mid-write left in ``folder``."""
    for path in Path(folder).iterdir():
        if path.name.startswith(".") and path.name.endswith(".tmp") and path.is_file():
            path.unlink(missing_ok=True)


def clean(value):
    """Make a value JSON-safe: NaN and infinities become None, numpy scalars plain numbers."""
    if isinstance(value, dict):
        return {str(k): clean(v) for k, v in value.items()}
    if isinstance(value, list | tuple):
        return [clean(v) for v in value]
    if hasattr(value, "tolist"):
        return clean(value.tolist())
    if isinstance(value, float) and not math.isfinite(value):
        return None
    return value


def json_text(document):
    """JSON text of a document (NaN as null), with a final newline."""
    return json.dumps(clean(document), indent=2, allow_nan=False) + "\n"


def csv_text(rows, columns):
    """CSV text of rows.

    Parameters
    ----------
    rows : list of dict
    columns : list of (key, header)
        e.g. ``("aw_seat", "aw_seat [m/s^2]")``.
    """
    buffer = io.StringIO()
    writer = csv.writer(buffer, lineterminator="\n")
    writer.writerow([header for _, header in columns])
    for row in rows:
        writer.writerow([_cell(row.get(key)) for key, _ in columns])
    return buffer.getvalue()


def _cell(value):
    """Format one CSV cell: floats with full precision, missing values empty."""
    if value is None:
        return ""
    if isinstance(value, bool | np.bool_):
        return str(bool(value))
    if isinstance(value, np.integer):
        return str(int(value))
    if isinstance(value, float | np.floating):  # numpy floats: their repr is np.float64(...)
        value = float(value)
        return "" if not math.isfinite(value) else repr(value)
    return str(value)


def provenance(command, config, seed):
    """The fields every output document starts with."""
    return {"ride_version": __version__, "command": command, "config": config, "seed": seed}


#: Columns a reference file of measured seat comfort must have.
REFERENCE_COLUMNS = ("speed [km/h]", "aw_seat [m/s^2]")


def read_reference(path):
    """Read measured seat comfort against speed: CSV with columns ``speed [km/h]`` and
    ``aw_seat [m/s^2]`` (others are ignored). Errors name the file and the row.

    Returns
    -------
    list of (int, float, float)
        Row number in the file, speed [km/h], aw_seat [m/s^2], in file order.
    """
    text = read_text(path, "reference")
    try:
        rows = list(csv.reader(io.StringIO(text, newline="")))
    except csv.Error as error:
        raise ConfigError(f"{path}: malformed CSV ({error})") from None
    if not rows:
        raise ConfigError(f"{path}: empty; expected a header {', '.join(REFERENCE_COLUMNS)}")
    header = [cell.strip() for cell in rows[0]]
    missing = [name for name in REFERENCE_COLUMNS if name not in header]
    if missing:
        raise ConfigError(f"{path}: row 1: expected columns {', '.join(REFERENCE_COLUMNS)}, "
                        f"missing {', '.join(missing)} (header {excerpt(','.join(header))})")
    where = [header.index(name) for name in REFERENCE_COLUMNS]
    entries = []
    for number, row in enumerate(rows[1:], start=2):
        if not row or all(not cell.strip() for cell in row):
            continue
        try:
            speed, value = (float(row[i]) for i in where)
        except (IndexError, ValueError):
            raise ConfigError(f"{path}: row {number}: expected a number in each of "
                            f"{', '.join(REFERENCE_COLUMNS)}, got {excerpt(','.join(row))}"
                              ) from None
        if not (math.isfinite(speed) and speed > 0 and math.isfinite(value) and value >= 0):
            raise ConfigError(f"{path}: row {number}: expected a positive speed and a "
                            f"non-negative aw_seat, got {excerpt(','.join(row))}")
        if any(speed == known for _, known, _ in entries):
            raise ConfigError(f"{path}: row {number}: speed {speed:g} km/h appears twice")
        entries.append((number, speed, value))
    if not entries:
        raise ConfigError(f"{path}: no data rows after the header")
    return entries


def fingerprint(document):
    """A short hash identifying a run's settings (checkpoints must match it)."""
    return hashlib.sha256(json_text(document).encode()).hexdigest()[:16]


def checkpoint_digest(arrays, stamp):
    """SHA-256 over every array of a checkpoint (name, dtype, shape, bytes), bound to the
    run's fingerprint: a changed value, a dropped batch or another run's arrays change it."""
    digest = hashlib.sha256(f"ride checkpoint {stamp}\n".encode())
    for name in sorted(arrays):
        array = np.ascontiguousarray(arrays[name])
        digest.update(f"{name} {array.dtype.str} {array.shape}\n".encode())
        digest.update(array.tobytes())
    return digest.hexdigest()


def write_checkpoint(path, arrays, stamp):
    """Save arrays, the run's fingerprint and their digest atomically as ``.npz``."""
    buffer = io.BytesIO()
    np.savez(buffer, fingerprint=np.array(stamp), digest=np.array(checkpoint_digest(arrays, stamp)),
             **arrays)
    atomic_write(path, buffer.getvalue())


#: Largest checkpoint read back: a journal of a million evaluations of 8 variables and 6
#: constraints is 120 MB [bytes].
CHECKPOINT_LIMIT = 256 * MIB


def read_checkpoint(path, stamp):
    """Arrays of a checkpoint written by :func:`write_checkpoint` for the same run.

    Raises
    ------
    ConfigError
        The file is damaged or edited (its digest does not match its arrays), or was written
        by a run with other settings.
    """
    content = read_bytes(path, "checkpoint", CHECKPOINT_LIMIT)
    try:
        with np.load(io.BytesIO(content), allow_pickle=False) as data:
            arrays = {key: data[key] for key in data.files}
    except (OSError, ValueError, zipfile.BadZipFile, EOFError) as error:
        raise ConfigError(f"{path}: damaged checkpoint ({error}); delete it to start that "
                          "algorithm again") from None
    if str(arrays.pop("fingerprint", "")) != stamp:
        raise ConfigError(f"{path}: checkpoint of a run with other settings (config, seed, "
                          "budget or version); it cannot be resumed by this run")
    if "digest" not in arrays:
        raise ConfigError(f"{path}: checkpoint without a digest (edited, or written by an "
                          "older ride); delete it to start that algorithm again")
    if str(arrays.pop("digest")) != checkpoint_digest(arrays, stamp):
        raise ConfigError(f"{path}: checkpoint does not match its digest (edited or damaged); "
                          "delete it to start that algorithm again")
    return arrays


def read_json(path):
    """A JSON document from a file (see :func:`ridecli.reading.read_text`); ConfigError naming
    the file when it cannot be read or parsed."""
    text = read_text(path)
    try:
        return json.loads(text)
    except json.JSONDecodeError as error:
        raise ConfigError(f"{path}: malformed JSON at line {error.lineno}") from None
    except RecursionError:
        raise ConfigError(f"{path}: malformed JSON (nested too deeply)") from None
    except ValueError as error:  # an integer of more than 4300 digits
        raise ConfigError(f"{path}: malformed JSON ({str(error).split(';')[0]})") from None


def read_record(directory, name, command, hint=""):
    """The record ``name`` a ``ride command`` run left in ``directory`` to be resumed.

    Raises
    ------
    ConfigError
        Nothing readable to resume (``hint`` says why that may be), or another command's file.
    """
    path = Path(directory) / name
    try:
        record = read_json(path)
    except ConfigError:
        raise ConfigError(f"{directory}: nothing to resume (no readable {name}{hint})") from None
    if record.get("command") != command or "config" not in record:
        raise ConfigError(f"{path}: not the record of a ride {command} run")
    return record

"""Output directories: a command's files are written as one unit, under a lock.

The rule (README, "Output directories"):

- ``claim(directory)`` at the start of a command, before any work: the directory is created
  and must be writable (else one error line naming it), and a lock (``.ride-lock``, an
  ``fcntl.flock``) keeps a second ride run out of it ("in use by another ride run (pid N)").
  Whatever a killed run left there is settled: an interrupted commit is completed, staging
  folders and hidden temporaries (``.name.xxx.tmp``) are removed.
- ``commit(directory, command, files)`` writes every file of the command into a hidden
  staging folder (``.ride-staging-<pid>``), then records the commit in ``.ride-commit.json``
  (the point after which the new set wins), moves the files into place and removes the
  previous run's files of the same command that the new set does not have (their names are in
  the manifest ``.ride-files.json``: per command, its files and the ride version). The moves are
  made with SIGINT and SIGTERM held back, so Ctrl-C or a scheduler never splits a set; a
  SIGKILL before the commit record leaves the previous set, after it the next ride run on the
  directory completes the new set before doing anything else.
- Other commands' files in the same directory are left alone (their names differ).
"""

from __future__ import annotations

import contextlib
import errno
import fcntl
import json
import os
import shutil
import signal
import threading
from pathlib import Path

from ridecli import __version__
from ridecli.errors import ConfigError, RideError
from ridecli.output import storage
from ridecli.reading import read_text

LOCK = ".ride-lock"
MANIFEST = ".ride-files.json"
COMMIT = ".ride-commit.json"
STAGING = ".ride-staging-"

#: Files a command wrote before manifests existed, removed when its next run has no manifest
#: entry (a run of ``optimise --algo pso`` after an older ``--algo all``).
LEGACY = {"optimise": ("best-*.yaml",)}

_HELD = {}  # absolute directory -> [lock descriptor, claims, directory if the claim made it]


class OutputError(RideError):
    """An output directory cannot be used."""


def _reason(error):
    return error.strerror or str(error)


def claim(directory, label="--out"):
    """Create ``directory``, check it is writable, lock it and settle what a killed run left.

    Claims by the same process nest; each needs a :func:`release`.
    """
    directory = Path(directory)
    key = os.path.abspath(directory)
    if key in _HELD:
        _HELD[key][1] += 1
        return directory
    if directory.exists() and not directory.is_dir():
        raise OutputError(f"{label} {directory}: not a directory")
    created = not directory.exists()
    try:
        directory.mkdir(parents=True, exist_ok=True)
        descriptor = os.open(directory / LOCK, os.O_RDWR | os.O_CREAT, 0o644)
    except OSError as error:
        raise OutputError(f"{label} {directory}: cannot write there ({_reason(error)})") from None
    try:
        fcntl.flock(descriptor, fcntl.LOCK_EX | fcntl.LOCK_NB)
    except OSError as error:
        holder = os.pread(descriptor, 32, 0).decode(errors="replace").strip() or "unknown"
        os.close(descriptor)
        if error.errno in (errno.EWOULDBLOCK, errno.EACCES):
            raise OutputError(f"{label} {directory}: in use by another ride run (pid {holder})"
                              ) from None
        raise OutputError(f"{label} {directory}: cannot lock ({_reason(error)})") from None
    try:
        os.ftruncate(descriptor, 0)
        os.pwrite(descriptor, f"{os.getpid()}\n".encode(), 0)
        probe = directory / f".ride-probe-{os.getpid()}.tmp"
        probe.write_bytes(b"")  # the lock file may exist already: prove that files can be made
        probe.unlink()
        _settle(directory)
    except OSError as error:
        os.close(descriptor)
        raise OutputError(f"{label} {directory}: cannot write there ({_reason(error)})") from None
    _HELD[key] = [descriptor, 1, directory if created else None]
    return directory


def release(directory):
    """Undo one :func:`claim`; the last one unlocks the directory, and removes it if the claim
    created it and the run wrote nothing there (a failed run leaves no empty folder)."""
    key = os.path.abspath(directory)
    held = _HELD.get(key)
    if held is None:
        return
    held[1] -= 1
    if held[1] == 0:
        del _HELD[key]
        created = held[2]
        try:
            if created is not None and [p.name for p in created.iterdir()] == [LOCK]:
                (created / LOCK).unlink()
                created.rmdir()
        except OSError:
            pass  # another run has just claimed it: leave it
        os.close(held[0])  # releases the flock


@contextlib.contextmanager
def claimed(directory, label="--out"):
    """:func:`claim` for the duration of a ``with`` block."""
    claim(directory, label)
    try:
        yield Path(directory)
    finally:
        release(directory)


def _settle(directory):
    """Complete an interrupted commit; remove staging folders and hidden temporaries."""
    record = directory / COMMIT
    if record.exists():
        intent = _record(record)  # written atomically by commit(); anything else is ignored
        if intent is not None and _valid_intent(intent):
            _apply(directory, intent)
        record.unlink(missing_ok=True)
    for folder in (directory, directory / "checkpoints"):
        if not folder.is_dir():
            continue
        for path in folder.iterdir():
            if path.name.startswith(STAGING) and path.is_dir():
                shutil.rmtree(path, ignore_errors=True)
        storage.remove_temporaries(folder)


def _record(path):
    """A JSON record ride left in an output directory, or None when it is not one (not a
    regular file, not JSON, nested absurdly deep)."""
    try:
        return json.loads(read_text(path, "record"))
    except (ConfigError, ValueError, RecursionError):
        return None


def _plain(name):
    """Whether ``name`` is a file name of this directory (not a path, not hidden): records
    name only such files, so an edited record cannot move or delete anything else."""
    return (isinstance(name, str) and name not in ("", ".", "..") and "/" not in name
            and not name.startswith("."))


def _valid_intent(intent):
    """Whether a commit record has the shape :func:`commit` writes, with plain names."""
    return (isinstance(intent, dict) and isinstance(intent.get("staging"), str)
            and intent["staging"].startswith(STAGING) and "/" not in intent["staging"]
            and all(isinstance(intent.get(key), list) and all(map(_plain, intent[key]))
                    for key in ("files", "remove"))
            and isinstance(intent.get("manifest"), dict))


def read_manifest(directory):
    """The manifest of ``directory``: command -> {ride_version, files} (plain file names
    only); empty if there is none or it is not one."""
    document = _record(Path(directory) / MANIFEST)
    if not isinstance(document, dict):
        return {}
    return {command: {"ride_version": entry.get("ride_version"),
                      "files": [name for name in entry.get("files", []) if _plain(name)]}
            for command, entry in document.items()
            if isinstance(entry, dict) and isinstance(entry.get("files", []), list)}


def _write(path, data):
    with open(path, "wb" if isinstance(data, bytes) else "w") as stream:
        storage.write_synced(stream, data)


def _fsync_directory(directory):
    descriptor = os.open(directory, os.O_RDONLY)
    try:
        os.fsync(descriptor)
    finally:
        os.close(descriptor)


def _apply(directory, intent):
    """Move the staged files into place, remove the replaced set's leftovers, write the
    manifest (idempotent: a commit interrupted at any step is completed by calling it again)."""
    staging = directory / intent["staging"]
    for name in intent["files"]:
        if (staging / name).exists():
            os.replace(staging / name, directory / name)
    for name in intent["remove"]:
        (directory / name).unlink(missing_ok=True)
    storage.atomic_write(directory / MANIFEST, json.dumps(intent["manifest"], indent=2) + "\n")
    shutil.rmtree(staging, ignore_errors=True)


def commit(directory, command, files, label="--out"):
    """Write ``files`` (name -> text or bytes) into ``directory`` as one unit, replacing the
    previous run of ``command`` there (see the module's rule)."""
    directory = Path(directory)
    with claimed(directory, label):
        staging = directory / f"{STAGING}{os.getpid()}"
        shutil.rmtree(staging, ignore_errors=True)
        mode = storage.file_mode()
        try:
            staging.mkdir()
            for name, data in files.items():
                _write(staging / name, data)
                os.chmod(staging / name, mode)
            _fsync_directory(staging)
        except OSError as error:
            shutil.rmtree(staging, ignore_errors=True)
            raise OutputError(f"{directory}: cannot write {command}'s files "
                              f"({_reason(error)}); the previous files are unchanged") from None
        manifest = read_manifest(directory)
        if command in manifest:
            previous = list(manifest[command].get("files", []))
        else:
            previous = sorted({path.name for pattern in LEGACY.get(command, ())
                               for path in directory.glob(pattern)})
        manifest[command] = {"ride_version": __version__, "files": list(files)}
        intent = {"staging": staging.name, "files": list(files),
                  "remove": [name for name in previous if name not in files],
                  "manifest": manifest}
        with _signals_deferred():
            try:
                storage.atomic_write(directory / COMMIT, json.dumps(intent) + "\n")
            except RideError:
                shutil.rmtree(staging, ignore_errors=True)
                raise
            try:
                _apply(directory, intent)
                (directory / COMMIT).unlink(missing_ok=True)
            except OSError as error:
                raise OutputError(f"{directory}: cannot move {command}'s files into place "
                                  f"({_reason(error)})") from None


@contextlib.contextmanager
def _signals_deferred():
    """Hold SIGINT and SIGTERM back for the duration of the block, then act on the first one
    that came. Handlers, not a signal mask: a mask is per thread, and the kernel delivers a
    process signal to any thread that does not block it (numba's workers, for one), after which
    Python runs the handler in the main thread all the same. Outside the main thread (where
    handlers cannot be set) the block runs as it is."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    caught = []
    previous = {number: signal.signal(number, lambda number, frame: caught.append(number))
                for number in (signal.SIGINT, signal.SIGTERM)}
    try:
        yield
    finally:
        for number, handler in previous.items():
            signal.signal(number, handler)
        if caught:
            signal.raise_signal(caught[0])

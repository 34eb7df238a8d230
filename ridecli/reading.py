"""Reading the files a user names (regular files only, of bounded size, decoded as UTF-8), and
short excerpts of what a user gave, for error messages.

Every failure becomes a :class:`ConfigError` with one line naming the file, so that a directory,
a FIFO (which would block forever), a device such as ``/dev/zero`` (which never ends), a symlink
loop, an oversized or a binary file is reported like any other bad input.
"""

from __future__ import annotations

import os
import reprlib
import stat

from ridecli.errors import ConfigError

MIB = 1 << 20

#: Limit of a config, a reference table or a run record [bytes]. The largest shipped config is
#: about 3 kB and a run record about 7 kB; 16 MiB is thousands of times that, and keeps the
#: parse of a hostile file within seconds and a few hundred megabytes.
TEXT_LIMIT = 16 * MIB

#: Limit of a measured road profile [bytes]: about ten million rows ``distance,elevation`` of
#: 25 characters, e.g. 100 km at 1 cm spacing, sixty times the longest run of the paper's
#: sweep (100 km/h for 60 s is 1.7 km); parsing needs about ten times the file's size, which
#: ``ridecli.road.read_profile_csv`` checks against the memory budget first.
PROFILE_LIMIT = 256 * MIB

_KINDS = {stat.S_IFDIR: "a directory", stat.S_IFIFO: "a named pipe",
          stat.S_IFCHR: "a character device", stat.S_IFBLK: "a block device",
          stat.S_IFSOCK: "a socket"}


def read_text(path, what="file", limit=TEXT_LIMIT):
    """The text of a regular UTF-8 file of at most ``limit`` bytes, without a leading byte
    order mark.

    The file is opened without blocking (a FIFO opens at once and is then refused) and is read
    at most ``limit + 1`` bytes far, so that files whose reported size is wrong (``/proc``) are
    bounded too.

    Parameters
    ----------
    path : str or path-like
    what : str
        What the file is, for the message, e.g. ``"road profile"``.
    limit : int
        Largest accepted size [bytes].

    Returns
    -------
    str

    Raises
    ------
    ConfigError
        ``path: cannot read <what> (reason)``.
    """
    data = read_bytes(path, what, limit)
    try:  # utf-8-sig: a leading byte order mark (spreadsheets' "CSV UTF-8") is not text
        return data.decode("utf-8-sig")
    except UnicodeDecodeError as error:
        line = data.count(b"\n", 0, error.start) + 1
        raise ConfigError(f"{path}: cannot read {what} (not UTF-8 text: byte "
                          f"0x{data[error.start]:02x} at line {line})") from None


def read_bytes(path, what="file", limit=TEXT_LIMIT):
    """The bytes of a regular file of at most ``limit`` bytes, read as :func:`read_text` reads
    (no FIFO, device or directory); ConfigError ``path: cannot read <what> (reason)`` otherwise."""
    try:
        descriptor = os.open(path, os.O_RDONLY | os.O_NONBLOCK | os.O_CLOEXEC)
    except OSError as error:
        raise ConfigError(f"{path}: cannot read {what} ({error.strerror})") from None
    try:
        kind = stat.S_IFMT(os.fstat(descriptor).st_mode)
        if kind != stat.S_IFREG:
            found = _KINDS.get(kind, "not a regular file")
            raise ConfigError(f"{path}: cannot read {what} ({found}, expected a regular file)")
        data = _read_at_most(descriptor, limit + 1)
    except OSError as error:
        raise ConfigError(f"{path}: cannot read {what} ({error.strerror})") from None
    finally:
        os.close(descriptor)
    if len(data) > limit:
        raise ConfigError(f"{path}: cannot read {what} (larger than the limit of "
                          f"{limit // MIB} MiB)")
    return data


def _read_at_most(descriptor, size):
    """Read from ``descriptor`` until end of file or ``size`` bytes [bytes]."""
    chunks, remaining = [], size
    while remaining > 0:
        chunk = os.read(descriptor, min(remaining, MIB))
        if not chunk:
            break
        chunks.append(chunk)
        remaining -= len(chunk)
    return b"".join(chunks)


#: Longest excerpt of a given value that an error message quotes [characters].
EXCERPT_LIMIT = 60

_REPR = reprlib.Repr()
_REPR.maxlevel, _REPR.maxdict, _REPR.maxlist, _REPR.maxtuple = 3, 4, 6, 6
_REPR.maxstring = _REPR.maxother = _REPR.maxlong = EXCERPT_LIMIT


def excerpt(value, limit=EXCERPT_LIMIT, quote=True):
    """A short text of a given value for an error message: its repr (``quote=False``: the
    string itself) of at most about ``limit`` characters, a longer string's length noted;
    bounded in time too, whatever the value's size.

    Parameters
    ----------
    value : object
    limit : int
        [characters]
    quote : bool
    """
    if isinstance(value, str) and len(value) > limit:
        head = repr(value[:limit]) if quote else value[:limit]
        return f"{head}... ({len(value)} characters)"
    text = _REPR.repr(value) if quote else str(value)
    return text if len(text) <= limit else f"{text[:limit]}..."

"""``ride init``: the shipped configs (``ridecli/configs/``, also ``configs/`` of a checkout) as
templates for a user to edit, each headed by the option that reads it."""

from __future__ import annotations

from importlib import resources
from pathlib import Path

from ridecli.errors import RideError

#: File-name prefix -> the option that reads such a file (the first that matches).
USES = (("road", "--road FILE of simulate, compare-damping, sweep, optimise, reproduce, road"),
        ("run", "--config FILE of simulate, compare-damping, sweep; --run FILE of optimise"),
        ("optimise", "--config FILE of ride optimise and ride reproduce"),
        ("pareto", "--config FILE of ride pareto"),
        ("", "--vehicle FILE of every command but road"))


def shipped():
    """The shipped configs: file name -> text, in name order."""
    folder = resources.files("ridecli").joinpath("configs")
    return {entry.name: entry.read_text() for entry in sorted(
        folder.iterdir(), key=lambda entry: entry.name) if entry.name.endswith(".yaml")}


def use(name):
    """How a shipped config is used, by its file name."""
    return next(text for prefix, text in USES if name.startswith(prefix))


def write(directory, force=False):
    """Write every shipped config into ``directory``, headed by how it is used.

    Parameters
    ----------
    directory : Path
        Created if missing.
    force : bool
        Replace files of the same names; otherwise any of them existing is refused before
        anything is written.

    Returns
    -------
    list of (Path, str)
        Each written file and how it is used.

    Raises
    ------
    RideError
        ``directory`` holds one of the files (without ``force``) or cannot be written.
    """
    from ridecli import __version__
    from ridecli.output import storage

    if not str(directory).strip():
        raise RideError("ride init: give a directory name, e.g. ride init my-configs")
    directory = Path(directory)
    if directory.is_symlink() and not directory.exists() or (
            directory.exists() and not directory.is_dir()):
        raise RideError(f"{directory}: not a directory")
    files = shipped()
    taken = [name for name in files if (directory / name).exists()]
    if taken and not force:
        raise RideError(f"{directory}: already holds {', '.join(taken)}; "
                        "add --force to replace them")
    try:
        directory.mkdir(parents=True, exist_ok=True)
    except OSError as error:
        raise RideError(f"{directory}: cannot write there ({error.strerror or error})") from None
    written = []
    for name, text in files.items():
        header = (f"# Written by ride init (ride {__version__}) from its shipped {name}; "
                  f"read with {use(name)}.\n")
        storage.atomic_write(directory / name, header + text)
        written.append((directory / name, use(name)))
    return written

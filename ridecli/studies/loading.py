"""The setup every study runs on: the loaded configs with their sources and overrides, and the
checks of a run's record before it is resumed."""

from __future__ import annotations

from dataclasses import dataclass, field

from ridecli import config as configuration
from ridecli.errors import ConfigError

#: The built-in run config of the commands that sweep speeds (compare-damping, sweep,
#: reproduce): the paper's speeds, and enough realisations for standard errors.
SWEEP_DEFAULTS = {"speeds": "30:100:10", "realisations": 8}

#: Run-config fields an optimisation study loads but does not read, with what it reads instead
#: (its own config's fields): a ``--set`` that sets one would change nothing, so it is refused.
#: A run file or mapping that sets them is a document shared with other commands (the API's
#: ``run=`` too), and is not refused; the record keeps it as given.
UNREAD_RUN = {
    "optimise": {"speeds": "set optimise.objective.speeds",
                 "method": "set optimise.objective.method",
                 "realisations": "set optimise.objective.realisations",
                 "damping": "it always evaluates the nonlinear dampers",
                 "equivalent_at": "it always evaluates the nonlinear dampers"},
    "pareto": {"speeds": "set pareto.speeds", "method": "set pareto.method",
               "realisations": "set pareto.realisations", "damping": "set pareto.damping",
               "equivalent_at": "its equivalent damping is each link's own coefficient"},
}

@dataclass
class Setup:
    """Validated configs of one run and their fully resolved documents."""

    vehicle: configuration.VehicleConfig
    road: configuration.RoadConfig
    run: configuration.RunConfig
    documents: dict
    optimise: configuration.OptimiseConfig | None = None
    #: How errors found after validation name each config: section -> file path or
    #: ``built-in <section> config``, and the overrides applied (``--set`` and options).
    sources: dict = field(default_factory=dict)
    overrides: tuple = ()

    def source_of(self, section, *path):
        """The label of the last override that set ``path`` of ``section`` (or a field inside
        it, or a mapping that holds it), else the section's file."""
        mine = [override for override in self.overrides if override.section == section]
        owner = configuration.setter(mine, tuple(path), inside=True)
        return owner.label if owner is not None else self.sources.get(section, f"{section} config")

#: The run-config fields each of these commands reads (the rest it loads and ignores): a
#: ``--set`` of another is refused.
READ_RUN = {"frf": ("speeds", "damping", "equivalent_at", "seed"),
            "modes": ("speeds", "damping", "equivalent_at", "seed"),
            "road": ("speeds", "duration", "time_step", "seed"),  # the length a run drives
            "damper plot": ("seed",)}


def load_setup(vehicle=None, road=None, run=None, overrides=(), run_options=None,
               run_defaults=None, optimise=None, options=(), sections=("vehicle", "road", "run"),
               pareto=None, study=None):
    """Load the configs (files or built-in defaults) with ``--set`` overrides.

    Parameters
    ----------
    vehicle, road, run, optimise, pareto : path, mapping, config model or None
        Each section's YAML file, document or validated config; None: the built-in one.
    overrides : sequence of str
        ``dotted.path=value``.
    run_options : dict, optional
        Command-line run options (``speeds``, ``seed``, ...), applied as overrides of the run
        config; ``None`` values are left out.
    run_defaults : dict, optional
        A command's own defaults for the built-in run config (e.g. ``compare-damping`` runs
        30:100:10 km/h); not applied over a run file, and overridden by ``--set`` and options.
    options : sequence of (label, section, path, value)
        Further command-line options as overrides of any section (``None`` values left out).
    sections : tuple of str
        The sections to load (add ``"optimise"`` for ``ride optimise``).
    study : str, optional
        The study the setup is for: an override of a run field it does not read is refused,
        naming the field an optimisation study reads instead (``optimise``, ``pareto``:
        :data:`UNREAD_RUN`) or the fields it reads (``frf``, ``modes``, ``road``,
        ``damper plot``: :data:`READ_RUN`); the command's own ``run_defaults`` are not checked.
    """
    parsed = []
    if run is None:
        for key, value in (run_defaults or {}).items():
            parsed.append(configuration.Override(f"default {key}", "run", (key,), value))
    defaults = len(parsed)
    parsed += [configuration.parse_override(text) for text in overrides]
    for key, value in (run_options or {}).items():
        if value is not None:
            label = configuration.option_label(key, value)
            parsed.append(configuration.Override(label, "run", (key,), value))
    for label, section, path, value in options:
        if value is not None:
            parsed.append(configuration.Override(label, section, tuple(path), value))
    for override in parsed:
        if override.section not in sections:  # it would be silently ignored
            raise ConfigError(f"{override.label}: this command reads no {override.section} "
                              f"config (it reads {', '.join(sections)})")
    files = {"vehicle": vehicle, "road": road, "run": run, "optimise": optimise,
             "pareto": pareto}
    loaded = {section: configuration.load(section, files[section], parsed)
              for section in sections}
    _refuse_unread_run(parsed[defaults:], study)  # valid, then read or refused
    return Setup(
        vehicle=loaded["vehicle"][0],
        road=loaded["road"][0],
        run=loaded["run"][0],
        documents={section: document for section, (_, document) in loaded.items()},
        optimise=loaded["optimise"][0] if "optimise" in loaded else None,
        sources={section: configuration.source_name(section, files[section])
                 for section in sections},
        overrides=tuple(parsed),
    )

def _refuse_unread_run(overrides, study):
    """Refuse an override of a run field ``study`` does not read (:data:`UNREAD_RUN`,
    :data:`READ_RUN`), naming what it reads instead."""
    unread, read = UNREAD_RUN.get(study, {}), READ_RUN.get(study)
    for override in overrides:
        if override.section != "run" or not override.path:
            continue
        field = override.path[0]
        if field in unread:
            raise ConfigError(f"{override.label}: [run -> {field}] this command does not read "
                              f"it with its {study} config: {unread[field]}")
        if read is not None and field not in read:
            raise ConfigError(f"{override.label}: [run -> {field}] ride {study} does not read "
                              f"it (it reads run.{', run.'.join(read)})")

def check_record(directory, name, command, hint="", fields=()):
    """Refuse the record ``name`` of ``directory`` unless it has the shape a ``ride command``
    run writes (a mapping with its command, a ``config`` mapping and each of ``fields``, name
    -> type, of its type) and this ride's version wrote it: resuming another version's run
    would mix two versions' results (a checkpoint carries the version too).

    Raises
    ------
    ConfigError
        Nothing readable, the wrong shape or another version; one line naming the file.
    """
    from pathlib import Path

    from ridecli import __version__
    from ridecli.output.storage import read_json

    path = Path(directory) / name
    try:
        record = read_json(path)
    except ConfigError:
        raise ConfigError(f"{directory}: nothing to resume (no readable {name}{hint})") from None
    if (not isinstance(record, dict) or record.get("command") != command
            or not isinstance(record.get("config"), dict)):
        raise ConfigError(f"{path}: not the record of a ride {command} run")
    for field_name, kind in fields:
        if not isinstance(record.get(field_name), kind):
            raise ConfigError(f"{path}: [{field_name}] expected {kind.__name__}, got "
                              f"{record.get(field_name)!r:.60}")
    if record.get("ride_version") != __version__:
        raise ConfigError(f"{path}: [ride_version] expected {__version__} (this ride), got "
                          f"{record.get('ride_version')!r:.40}; start a new run")
    return record

def check_checkpoint_folder(directory):
    """Before an optimisation into ``directory``: its checkpoint folder, if there is one, must
    be a directory (a file of that name ended the run in a NotADirectoryError traceback)."""
    from pathlib import Path

    from ridecli.studies.optimisation import CHECKPOINTS

    folder = Path(directory) / CHECKPOINTS
    if folder.exists() and not folder.is_dir():
        raise ConfigError(f"--out {directory}: {folder} is not a directory (the run keeps its "
                          "checkpoints there); move it away or choose another --out")

def load_resolved(documents, source, sections=("vehicle", "road", "run")):
    """A Setup from the resolved documents an earlier run recorded (``run.json``)."""
    if not isinstance(documents, dict):
        raise ConfigError(f"{source}: [config] expected a mapping of the configs, got "
                          f"{type(documents).__name__}")
    missing = [section for section in sections if section not in documents]
    if missing:
        raise ConfigError(f"{source}: [config -> {missing[0]}] expected the resolved "
                          f"{missing[0]} config, got nothing")
    models = {section: configuration.validate(section, document, f"{source}: {section}")
              for section, document in documents.items()}
    return Setup(vehicle=models["vehicle"], road=models["road"], run=models["run"],
                 documents=documents, optimise=models.get("optimise"),
                 sources={section: f"{source}: {section}" for section in documents})

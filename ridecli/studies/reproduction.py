"""``ride reproduce``: the paper end to end, stage by stage, resumable.

Stages, each writing into its own folder of ``out``:

1. ``compare-damping/``: nonlinear against equivalent dampers (Figure 7);
2. ``optimise/``: CS, DIRECT, GA and PSO at equal budgets (Table 3, Figure 9);
3. ``sweep/``: the original against the best design found (Table 4, Figure 10);
4. ``road/``: the road profile and its PSD against the ISO 8608 line (Figure 4);
5. ``report.md``: one page for a vehicle engineer (``ridecli/studies/report.py``).

``reproduce.json`` records the resolved settings and the finished stages; ``--resume`` skips
those and continues the optimiser from its checkpoint. Every stage calls the same library
function as the individual command, with the same configs and seed, so its numbers are those
of the command run alone.
"""

from __future__ import annotations

import time
from functools import partial
from pathlib import Path

import numpy as np

from ridecli import studies
from ridecli.algorithms import ALGORITHMS, PAPER_ALGORITHMS
from ridecli.errors import ConfigError
from ridecli.output import directories, plots, storage
from ridecli.studies import optimisation, optimisation_outputs, report, writers
from ridecli.studies.beside import Beside, Shared
from ridecli.studies.events import stationary_road
from ridecli.studies.optimisation_results import OptimiseResult
from ridecli.studies.results import SCHEMA_VERSION

STAGES = ("compare-damping", "optimise", "sweep", "road", "report")
MANIFEST = "reproduce.json"

#: The stages that need no other's files, run in a process beside this one's when the run
#: config leaves the executor to ride (:func:`ridecli.studies.optimisation.lanes`): their
#: rows still follow :data:`STAGES`, and a stage waits for those it needs (:data:`NEEDS`).
BESIDE = ("compare-damping", "road")
NEEDS = {"sweep": ("optimise",), "report": STAGES[:-1]}

#: The stages beside held back until the sweep's speeds shared with that process are
#: queued (:class:`ridecli.studies.beside.Shared`): it runs them while this process ends the
#: sweep (its table and figure), instead of its share of the speeds waiting for them.
LATER = ("road",)

#: ``--quick``: the same pipeline with small budgets (for the tests), as config overrides.
QUICK = [("--quick", "run", ("duration",), 10.0), ("--quick", "run", ("transient",), 2.0),
         ("--quick", "run", ("realisations",), 2), ("--quick", "run", ("speeds",), "30:100:35"),
         ("--quick", "optimise", ("budget",), 100),
         ("--quick", "optimise", ("final_realisations",), 2)]

#: Road stage: profile shown and Welch segment of the spatial PSD [m].
PROFILE_SHOWN = 200.0
PSD_SEGMENT = 163.84


def load(vehicle=None, road=None, optimise=None, overrides=(), options=(), quick=False):
    """The setup of a fresh run: the vehicle, road and optimise configs (files, or the
    built-in ones when None), ``--set`` overrides, options; the optimise config is checked
    against the vehicle (its variables' paths, its terms) before any stage runs."""
    setup = studies.load_setup(vehicle, road, overrides=overrides, optimise=optimise,
                               options=(*(QUICK if quick else ()), *options),
                               run_defaults=studies.SWEEP_DEFAULTS,
                               sections=("vehicle", "road", "run", "optimise"))
    optimisation.build_problem(setup)  # refused now, not after the first stage's work
    return setup


def read_manifest(out):
    """The record of an unfinished run in ``out``."""
    record = studies.check_record(out, MANIFEST, "reproduce", fields=(("rows", list),))
    if not all(isinstance(row, dict) and row.get("stage") in STAGES
               and isinstance(row.get("seconds"), float | int) for row in record["rows"]):
        raise ConfigError(f"{out / MANIFEST}: [rows] expected records of a stage and its "
                          f"seconds, got {record['rows']!r:.60}")
    if record.get("complete"):
        raise ConfigError(f"{out}: that run finished; start a new one without --resume")
    return record


def _best_algorithm(run):
    """The algorithm whose best design has the lowest objective among the feasible ones
    (by the optimiser's method), else the least violating."""
    results = run.results
    feasible = [name for name, result in results.items() if result.success]
    if feasible:
        return min(feasible, key=lambda name: results[name].fun)
    return min(results, key=lambda name: results[name].violation)


def _bands(wavenumber, power, per_octave=12):
    """Welch PSD averaged in log-spaced bands (``per_octave`` per octave), keeping the
    spectrum's shape with few points: band centres (geometric mean) and mean PSD."""
    positive = (wavenumber > 0) & (wavenumber < wavenumber[-1])  # no DC, no halved Nyquist bin
    wavenumber, power = wavenumber[positive], power[positive]
    edges = wavenumber[0] * 2.0 ** (np.arange(0, np.log2(wavenumber[-1] / wavenumber[0])
                                              * per_octave + 2) / per_octave)
    index = np.digitize(wavenumber, edges)
    centres, means = [], []
    for band in np.unique(index):
        members = index == band
        centres.append(np.exp(np.mean(np.log(wavenumber[members]))))
        means.append(np.mean(power[members]))
    return np.array(centres), np.array(means)


def _road_stage(setup, folder):
    """Profile and spatial PSD of realisation 0 against the ISO 8608 line (Figure 4)."""
    from scipy import signal

    road = stationary_road(setup)
    distance, elevation = studies.road_profile(setup)
    dx = setup.road.dx
    wavenumber, measured = signal.welch(elevation, fs=1.0 / dx,
                                        nperseg=min(elevation.size, int(PSD_SEGMENT / dx)))
    wavenumber, measured = _bands(wavenumber, measured)
    spectrum = road.spectrum
    line = spectrum.iso(wavenumber)
    model = road.psd(wavenumber)
    keep = wavenumber > 0
    rows = [{"n": float(n), "profile": float(p), "iso": float(i), "model": float(m)}
            for n, p, i, m in zip(wavenumber[keep], measured[keep], line[keep], model[keep],
                                  strict=True)]
    columns = [("n", "n [cycles/m]"), ("profile", "profile Gq [m^3]"),
               ("iso", "ISO 8608 line [m^3]"), ("model", "road model Gq [m^3]")]
    shown = distance <= PROFILE_SHOWN
    label = (f"ISO 8608 class {setup.road.road_class}" if setup.road.road_class
             else "ISO 8608 line")
    directories.commit(folder, "road", {"psd.csv": storage.csv_text(rows, columns),
                                   "road.png": plots.road_figure(
        distance[shown], elevation[shown], wavenumber, measured, line, model, label)})
    band = (wavenumber >= 0.05) & (wavenumber <= 5.0)
    return {"road_class": setup.road.road_class, "gq_n0": spectrum.gq_n0,
            "length": float(distance[-1]), "dx": dx, "rms": float(np.std(elevation)),
            "psd_over_iso_median": float(np.median(measured[band] / line[band]))}


#: Units of ``reproduce.json``'s records: the stages' times and the road stage's figures
#: (``psd_over_iso_median``: of the profile's PSD over the ISO line, 0.05-5 cycles/m).
UNITS = {"stage": None, "seconds": "s"}
ROAD_UNITS = {"road_class": None, "gq_n0": "m^3", "length": "m", "dx": "m", "rms": "m",
              "psd_over_iso_median": "-"}


def reproduce(setup, out, resume=False, stage_progress=None, optimise_progress=None):
    """Run (or continue) every stage into ``out``.

    Parameters
    ----------
    setup : Setup
        With an optimise config.
    out : Path
    resume : bool
        Skip the stages ``reproduce.json`` lists as finished; continue the optimiser.
    stage_progress : callable, optional
        ``stage_progress(index, name, state, seconds)``, state ``start``, ``done``, ``skip``.
    optimise_progress : callable, optional
        Passed to the optimiser (see :func:`ridecli.studies.optimisation.optimise`).

    Returns
    -------
    dict
        The record written to ``reproduce.json``: settings, ``complete``, ``rows`` (each
        finished stage with its seconds) and the road stage's figures (``road``).
    """
    out = Path(out)
    path = out / MANIFEST
    if resume:
        record = read_manifest(out)
    else:
        if path.exists():
            try:
                earlier = storage.read_json(path)
            except ConfigError:
                earlier = {}
            if isinstance(earlier, dict) and not earlier.get("complete", True):
                raise ConfigError(f"{out}: holds an unfinished ride reproduce; continue it with "
                                  f"--resume, or choose another --out")
        record = {"schema_version": SCHEMA_VERSION,
                  **storage.provenance("reproduce", setup.documents, setup.run.seed),
                  "complete": False, "units": UNITS, "rows": [],
                  "section_units": {"road": ROAD_UNITS}}
        storage.atomic_write(path, storage.json_text(record))
        (out / "report.md").unlink(missing_ok=True)  # the previous run's: its stages go now
    done = {row["stage"]: row["seconds"] for row in record["rows"]}
    beside = [name for name in BESIDE if name not in done]
    lane = None
    if beside and optimisation.lanes(setup, STAGES) > 1:
        from ridecli.solvers import time as time_solver

        time_solver.warmup()  # compiled here, announced, if the cache missed: not in both
        lane = Beside(partial(_timed_stage, setup, out, resume), beside,
                      later=() if "sweep" in done else LATER)
    rows = _Rows(record, path, lane, stage_progress)
    try:
        for index, name in enumerate(STAGES, start=1):
            if name in done:
                if stage_progress:
                    stage_progress(index, name, "skip", done[name])
                continue
            if lane is not None and name in lane:
                lane.start(name)
                rows.waiting.append((index, name))
            elif any(earlier in NEEDS.get(name, ()) for _, earlier in rows.waiting):
                rows.settle(block=True)
            if stage_progress:
                stage_progress(index, name, "start", 0.0)
            if lane is not None and name in lane:
                continue
            shared = Shared(lane, name) if lane is not None and name == "sweep" else None
            result = _timed_stage(setup, out, resume, name, record, rows.polling(
                optimise_progress), shared)
            rows.settle(block=True)  # the stages before this one
            rows.finish(index, name, *result)
    except BaseException:
        if lane is not None:
            lane.close(abort=True)  # Ctrl-C, SIGTERM or an error: its stages run on --resume
        raise
    if lane is not None:
        lane.close()
    return record


class _Rows:
    """``reproduce.json``'s rows, in the order of :data:`STAGES` whichever process ran each
    stage: a stage run beside is recorded once it and every stage before it have finished,
    its ``done`` shown after the stage this process was running (not amid its progress)."""

    def __init__(self, record, path, lane, stage_progress):
        self.record, self.path, self.lane = record, path, lane
        self.stage_progress = stage_progress
        self.waiting = []  # (index, name) of the stages started beside, not yet recorded
        self.unshown = []  # (index, name, seconds) recorded, their ``done`` not yet shown

    def finish(self, index, name, seconds, figures=None, show=True):
        """Record a finished stage (``figures``: the road stage's) and write the manifest."""
        if figures is not None:
            self.record["road"] = figures
        self.record["rows"].append({"stage": name, "seconds": seconds})
        self.record["complete"] = len(self.record["rows"]) == len(STAGES)
        storage.atomic_write(self.path, storage.json_text(self.record))
        self.unshown.append((index, name, seconds))
        if show and self.stage_progress:
            for shown in self.unshown:
                self.stage_progress(shown[0], shown[1], "done", shown[2])
        if show:
            self.unshown = []

    def settle(self, block=False):
        """Record the waiting stages that finished (``block``: wait for them), in order, each
        once every stage before it is recorded."""
        while self.waiting:
            index, name = self.waiting[0]
            recorded = {row["stage"] for row in self.record["rows"]}
            if not set(STAGES[:index - 1]) <= recorded or not (block or self.lane.done(name)):
                return
            self.waiting.pop(0)
            self.finish(index, name, *self.lane.result(name), show=block)

    def polling(self, progress):
        """``progress`` (the optimiser's callback) that also records the stages beside as
        they finish, so that an interrupted optimiser does not lose them."""
        if not self.waiting:
            return progress

        def polled(*arguments):
            self.settle()
            if progress is not None:
                progress(*arguments)

        return polled


def _timed_stage(setup, out, resume, name, record=None, optimise_progress=None, shared=None):
    """Run one stage in its claimed folder: (seconds, the road stage's figures or None)."""
    start = time.perf_counter()
    folder = out / name
    with directories.claimed(out if name == "report" else folder):
        figures = _stage(setup, out, folder, name, resume, record, optimise_progress, shared)
    return time.perf_counter() - start, figures


def _stage(setup, out, folder, name, resume, record, optimise_progress, shared=None):
    """Run one stage, writing its files into ``folder`` (``report.md`` into ``out``); the
    road stage returns its figures. ``shared``: the sweep's speeds shared with the process
    beside (:class:`ridecli.studies.beside.Shared`)."""
    if name == "compare-damping":
        writers.write_compare_damping(setup, studies.compare_damping(setup), folder)
    elif name == "optimise":
        continuing = resume and (folder / optimisation.MANIFEST).exists()
        studies.check_checkpoint_folder(folder)
        run = optimisation.optimise(setup, PAPER_ALGORITHMS, folder, continuing,
                                    optimise_progress)
        optimisation_outputs.write_outputs(run, folder, plots.convergence(run))
    elif name == "sweep":
        run = OptimiseResult.from_dict(storage.read_json(out / "optimise" / "table3.json"))
        best = _best_algorithm(run)
        result = studies.sweep(setup, out / "optimise" / f"best-{best}.yaml", executor=shared)
        result.design_algorithm = ALGORITHMS[best].label
        writers.write_sweep(result, folder)
    elif name == "road":
        return _road_stage(setup, folder)
    else:
        directories.commit(out, "reproduce", {"report.md": report.markdown(out, record)})
    return None

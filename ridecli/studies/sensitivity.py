"""``ride sensitivity`` as library functions: global sensitivity of the eq. (22) terms (f1..f5,
those the optimise config names) to its variables over their bounds.

The designs are evaluated in batches through the optimisation problem
(:meth:`ridecli.studies.problem.SuspensionProblem.details`, statlin by default), each term at each
objective speed is one response, normalised by its value at the original design (Sobol indices
do not depend on the scale; Morris effects become fractions of the original value), and the
indices come from :mod:`ridecli.algorithms.sensitivity` (SALib).

With a design (``--design``), the active bounds and local elasticities there
(:mod:`ridecli.studies.active_bounds`). Output files (``write_outputs``):
``sensitivity.csv``/``.json``, ``sensitivity.png`` and ``active-bounds.csv``, as one unit
(:func:`ridecli.output.directories.commit`); ``sensitivity-run.json`` (the resolved settings)
and ``sensitivity-checkpoint.npz`` (the responses of the chunks evaluated so far) while a run
with a directory is unfinished.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import ClassVar

import numpy as np

from ridecli.studies import execution
from ridecli.studies.results import Result, csv_columns

#: Most designs per call of the problem: bounds the memory of one statlin batch.
BATCH = 256

#: Chunks of the sample (at most :data:`BATCH` designs each): a checkpoint after each.
CHUNKS = 10

MANIFEST = "sensitivity-run.json"
CHECKPOINT = "sensitivity-checkpoint.npz"

#: Default ``--samples``: Sobol's base sample N (N (d + 2) evaluations) and Morris trajectories.
DEFAULT_SAMPLES = {"sobol": 512, "morris": 64}

#: Largest ``--samples``: 2^20 base samples are 10 M evaluations of the paper's problem, hours.
MAX_SAMPLES = 2**20

#: Units of the rows of each method (an index is a fraction: of the variance for Sobol, of the
#: original value of the response per full range of the variable for Morris).
ROW_UNITS = {
    "sobol": {"variable": None, "term": None, "response": None, "speed_kmh": "km/h",
              "s1": "-", "s1_conf": "-", "st": "-", "st_conf": "-"},
    "morris": {"variable": None, "term": None, "response": None, "speed_kmh": "km/h",
               "mu": "-", "mu_star": "-", "mu_star_conf": "-", "sigma": "-"},
}

DESCRIPTIONS = {
    "s1": "first-order Sobol index: the share of the response's variance due to the variable "
          "alone",
    "s1_conf": "half-width of the 95 % bootstrap confidence interval of s1",
    "st": "total-order Sobol index: the share of the variance involving the variable, "
          "interactions included",
    "st_conf": "half-width of the 95 % bootstrap confidence interval of st",
    "mu": "mean elementary effect, over the original value, per full range of the variable",
    "mu_star": "mean absolute elementary effect (Campolongo's mu*), same scale as mu",
    "mu_star_conf": "half-width of the 95 % bootstrap confidence interval of mu_star",
    "sigma": "standard deviation of the elementary effects (nonlinearity, interactions)",
}


@dataclass
class SensitivityResult(Result):
    """``ride sensitivity``: one row per variable and response (term at an objective speed).

    Attributes
    ----------
    method : str
        ``sobol`` or ``morris``.
    samples : int
        Sobol's base sample N, or the number of Morris trajectories.
    evaluations : int
        Designs evaluated: N (d + 2) for Sobol, N (d + 1) for Morris.
    evaluation_method : str
        How each design was evaluated (the optimise config's ``objective.method``).
    descriptions : dict
        Index key -> what it is.
    variables : list of dict
        ``name``, ``path``, ``unit``, ``lower``, ``upper``, ``original``.
    responses : list of dict
        ``term``, ``response``, ``speed_kmh``, ``original`` (the value at the original design)
        and ``unit`` (the response's).
    design_file : str or None
        The design of ``active_bounds`` (``--design``).
    active_bounds : list of dict or None
        At that design, per variable and response: ``variable``, ``active``, ``position``,
        ``term``, ``response``, ``elasticity``, ``gain_per_percent_range``
        (:func:`ridecli.studies.active_bounds.active_bounds`).
    """

    command: ClassVar[str] = "sensitivity"

    method: str = "sobol"
    samples: int = 0
    evaluations: int = 0
    evaluation_method: str = "statlin"
    descriptions: dict = field(default_factory=dict)
    variables: list = field(default_factory=list)
    responses: list = field(default_factory=list)
    design_file: str | None = None
    active_bounds: list | None = None

    def header(self):
        head = {"method": self.method, "samples": self.samples,
                "evaluations": self.evaluations, "evaluation_method": self.evaluation_method,
                "descriptions": self.descriptions}
        if self.design_file is not None:
            head["design_file"] = self.design_file
        return head

    def sections(self):
        from ridecli.studies.active_bounds import UNITS

        return {"variables": (self.variables, None),
                "responses": (self.responses, {"speed_kmh": "km/h"}),
                "active_bounds": (self.active_bounds, UNITS)}

    def ranking(self, term, key=None):
        """The variables by decreasing index of a term (``f1``): ``st`` for Sobol, ``mu_star``
        for Morris, or ``key``."""
        key = key or ("st" if self.method == "sobol" else "mu_star")
        rows = [row for row in self.rows if row["term"] == term]
        return [row["variable"] for row in sorted(rows, key=lambda row: -row[key])]

    def plot(self):
        from ridecli.output import sensitivity_plot

        return sensitivity_plot.sensitivity_figure(self)


def chunk_size(method, samples, dimensions):
    """Designs per chunk: a tenth of the sample, rounded up, at most :data:`BATCH`."""
    from ridecli.algorithms.sensitivity import evaluations

    return min(BATCH, math.ceil(evaluations(method, samples, dimensions) / CHUNKS))


def load_study(vehicle, road, run, config, overrides=(), options=()):
    """The setup of ``ride sensitivity``: with an optimise config (the built-in one when
    ``config`` is None) or a pareto config (one that names ``objectives``), each as its own
    section, so that errors name its fields."""
    from ridecli import config as configuration
    from ridecli.studies.loading import load_setup

    section = configuration.study_section(config)
    return load_setup(vehicle, road, run, overrides, options=options,
                      sections=("vehicle", "road", "run", section), study=section,
                      **{section: config})


def run_record(setup, method, samples, design, values):
    """``sensitivity-run.json``: the resolved configs, seed, method, samples and design (as
    given, with its variables' values, so that a changed file does not resume)."""
    from ridecli.output import storage

    return {**storage.provenance("sensitivity", setup.documents, setup.run.seed),
            "method": method, "samples": samples,
            "design": None if design is None or isinstance(design, dict) else str(design),
            "design_values": None if values is None else [float(v) for v in values]}


def sensitivity(setup, method="sobol", samples=None, design=None, progress=None,
                directory=None, resume=False):
    """Sensitivity indices of the setup's optimisation terms to its variables.

    Parameters
    ----------
    setup : Setup
        With an optimise config (variables and bounds, terms, speeds, method).
    method : {"sobol", "morris"}
    samples : int, optional
        Sobol's base sample N (a power of 2), or Morris trajectories; default
        :data:`DEFAULT_SAMPLES`.
    design : path or mapping, optional
        A vehicle (e.g. ``best-pso.yaml`` of ``ride optimise``): adds its active bounds and
        local elasticities (:mod:`ridecli.studies.active_bounds`).
    progress : callable, optional
        ``progress(done, total)`` designs evaluated, after each chunk (:func:`chunk_size`).
    directory : Path, optional
        Where ``sensitivity-run.json`` and the checkpoint go (after each chunk); without it
        nothing can be resumed.
    resume : bool
        Continue from the checkpoint in ``directory``: its last chunk is evaluated again and
        must give the same values to the bit.

    Returns
    -------
    SensitivityResult
    """
    from ridecli.algorithms import sensitivity as indices
    from ridecli.algorithms.base import CheckpointError
    from ridecli.errors import ConfigError
    from ridecli.responses import unit_of

    if method not in indices.METHODS:
        raise ConfigError(f"--method {method}: expected one of {', '.join(indices.METHODS)}")
    samples = DEFAULT_SAMPLES[method] if samples is None else samples
    if isinstance(samples, bool) or not isinstance(samples, int | np.integer):
        raise ConfigError(f"--samples {samples!r:.40}: expected a whole number")
    if not 2 <= samples <= MAX_SAMPLES:
        raise ConfigError(f"--samples {samples}: expected 2 to {MAX_SAMPLES}")
    samples = int(samples)
    from ridecli.studies import active_bounds

    problem, variables = _problem(setup)
    values = None if design is None else active_bounds.design_values(variables, design)
    columns = active_bounds.response_columns(problem)
    reference = problem.reference  # (S, T) at the original design, SI
    record = run_record(setup, method, samples, design, values)
    done, saved = _checkpoint(record, directory, resume)
    responses = Responses(problem, columns)
    executor = execution.executor(setup, responses)
    try:
        found = indices.indices(lambda designs: executor.evaluate(responses, designs)[0],
                                problem.lower, problem.upper, method, samples,
                                setup.run.seed, chunk_size(method, samples, len(problem.lower)),
                                progress, done, saved)
    except CheckpointError as error:
        executor.close(abort=True)
        raise CheckpointError(f"{Path(directory) / CHECKPOINT}: {error}") from None
    except BaseException:
        executor.close(abort=True)  # Ctrl-C, SIGTERM or an error: no worker outlives it
        raise
    executor.close()
    names = list(variables)
    rows = []
    for k, (_, s, term, response) in enumerate(columns):
        for v, name in enumerate(names):
            row = {"variable": name, "term": term, "response": response,
                   "speed_kmh": float(problem.speeds_kmh[s])}
            row.update({key: float(value[v, k]) for key, value in found.values.items()})
            rows.append(row)
    units = problem.build.units(variables)
    local = None if values is None else active_bounds.active_bounds(
        problem, values, names, columns, weighted=setup.optimise is not None)
    factors = {name: factor for name, (_, factor) in problem.terms.items()}
    notes = []
    if method == "sobol" and samples & (samples - 1):
        notes.append(f"--samples {samples} is not a power of 2: the Sobol' sequence is "
                     "balanced only at powers of 2, so the indices converge more slowly")
    return SensitivityResult(
        config=setup.documents, seed=setup.run.seed, units=dict(ROW_UNITS[method]), rows=rows,
        notes=notes, method=method, samples=samples, evaluations=found.evaluations,
        evaluation_method=problem.settings.method,
        descriptions={key: DESCRIPTIONS[key] for key in found.values},
        variables=[{"name": name, "path": variable.path, "unit": unit,
                    "lower": variable.lower, "upper": variable.upper,
                    "original": float(original),
                    **({} if values is None else {"design": float(values[v])})}
                   for v, ((name, variable), unit, original) in enumerate(zip(
                       variables.items(), units, problem.original, strict=True))],
        responses=[{"term": term, "response": response,
                    "speed_kmh": float(problem.speeds_kmh[s]),
                    "original": float(reference[s, i] / factors[term]),
                    "unit": unit_of(response)} for i, s, term, response in columns],
        design_file=None if design is None or isinstance(design, dict) else str(design),
        active_bounds=local)


class Responses:
    """The responses of a batch of designs: each column's term (see
    :func:`ridecli.studies.active_bounds.response_columns`) over the original design's, as a
    problem of the executors (``evaluate(designs) -> (responses (n, k),)``; it pickles).

    Parameters
    ----------
    problem : SuspensionProblem
    columns : list of tuple
        ``(term index, speed index, term, response)``.
    """

    def __init__(self, problem, columns):
        self.problem = problem
        self.settings = problem.settings
        self.columns = [(i, s) for i, s, _, _ in columns]

    def evaluate(self, designs):
        """The responses (n, k) of the designs (n, d), as a one-element tuple."""
        terms = self.problem.details(designs)["terms"]  # (n, S, T), SI
        reference = self.problem.reference  # (S, T) at the original design, SI
        return (np.stack([terms[:, s, i] / reference[s, i] for i, s in self.columns],
                         axis=1),)


def _problem(setup):
    """The suspension problem of a setup and its variables: the optimise config's terms (f1..f5
    of eq. 22) at its speeds, or a pareto config's response keys (those its objectives sum) at
    its speeds.

    Raises
    ------
    ConfigError
        The config has operating conditions (a robust problem has no per-speed terms).
    """
    from ridecli.errors import ConfigError

    section = "optimise" if setup.optimise is not None else "pareto"
    if section == "optimise":
        from ridecli.studies.optimisation import build_problem

        config = setup.optimise
    else:
        from ridecli.studies import pareto

        config = pareto.load_config(setup)
    if config.conditions is not None:
        raise ConfigError(f"{setup.source_of(section, 'conditions')}: [conditions] ride "
                          "sensitivity studies one operating condition; remove the conditions "
                          "section (or study each condition by its own --set overrides)")
    if section == "optimise":
        return build_problem(setup), config.variables
    return pareto.build_problem(setup, config).suspension, config.variables


def _checkpoint(record, directory, resume):
    """The responses a checkpoint holds (or None) and the function saving one after each
    chunk (or None without a directory).

    Raises
    ------
    ConfigError
        ``directory`` holds an unfinished run and ``resume`` is not given, or its checkpoint
        is damaged, edited or of other settings.
    """
    from ridecli.errors import ConfigError
    from ridecli.output import storage

    if directory is None:
        return None, None
    stamp = storage.fingerprint(execution.settled(record))
    path = Path(directory) / CHECKPOINT
    done = None
    if path.exists() and resume:
        done = storage.read_checkpoint(path, stamp).get("responses")
        if done is None:
            raise ConfigError(f"{path}: checkpoint without responses; delete it to start again")
    elif path.exists():
        raise ConfigError(f"{directory}: holds the checkpoint of an unfinished ride sensitivity "
                          f"run; continue it with --resume {directory}, or choose another --out")
    first = [not resume]

    def saved(responses):
        if first[0]:
            storage.atomic_write(Path(directory) / MANIFEST, storage.json_text(record))
            first[0] = False
        storage.write_checkpoint(path, {"responses": responses}, stamp)

    return done, saved


def write_outputs(result, out):
    """``sensitivity.csv``, ``sensitivity.json``, ``sensitivity.png`` and, with a design,
    ``active-bounds.csv`` of a :class:`SensitivityResult`, as one unit; then remove the run's
    checkpoint."""
    from ridecli.output import directories, plots, sensitivity_plot, storage
    from ridecli.studies.active_bounds import UNITS

    files = {"sensitivity.csv": storage.csv_text(result.rows, csv_columns(result.units)),
             "sensitivity.json": storage.json_text(result.to_dict()),
             "sensitivity.png": plots.png(sensitivity_plot.sensitivity_figure(result))}
    if result.active_bounds is not None:
        files["active-bounds.csv"] = storage.csv_text(result.active_bounds, csv_columns(UNITS))
    directories.commit(out, "sensitivity", files)
    (Path(out) / CHECKPOINT).unlink(missing_ok=True)
    (Path(out) / MANIFEST).unlink(missing_ok=True)

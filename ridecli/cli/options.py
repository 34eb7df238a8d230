"""Every command-line option: its typer declaration (help, unit, panel, what to type).

Which config field each option sets is one table, :data:`ridecli.studies.settings.SETTINGS`,
shared with the Python API: from it come the config overrides a command passes to
:func:`ridecli.studies.load_setup` and, with ``--resume``, the refusal of every such option (the
run's record holds them all). Options that are not listed there (``--json``, ``--out`` of
``ride reproduce``, ``--resume``) choose what is shown or where, not what is computed.
"""

from __future__ import annotations

import re
from enum import StrEnum
from pathlib import Path
from typing import Annotated

import typer
from rich.markup import escape


def help_text(text):
    """Help as typer's rich help prints it literally: brackets escaped, and an empty style
    after each colon so that ``30:100:10`` is not read as the emoji code ``:100:``."""
    return re.sub(r":(?=\S)", ":[default][/default]", escape(text))


def option(kind, flag, text, panel, metavar=None):
    """An optional option whose help states its unit and default, in a help panel
    (``Inputs``, ``Run settings``, ``Output``), with a metavar saying what to type."""
    return Annotated[kind | None, typer.Option(flag, help=help_text(text), show_default=False,
                                               rich_help_panel=panel, metavar=metavar)]


def switch(flags, text, panel=None):
    """A flag (no value) in a help panel."""
    return Annotated[bool, typer.Option(*flags, help=help_text(text), rich_help_panel=panel,
                                        metavar="")]


class Method(StrEnum):
    """Solution methods."""

    time = "time"
    frequency = "frequency"
    statlin = "statlin"


class Damping(StrEnum):
    """Damper models."""

    nonlinear = "nonlinear"
    equivalent = "equivalent"


class RoadMethod(StrEnum):
    """Road profile generators."""

    ou = "ou"
    spectral = "spectral"
    file = "file"


class Objective(StrEnum):
    """Eq. (22) forms."""

    normalised = "normalised"
    raw = "raw"


class ObjectiveMethod(StrEnum):
    """Objective evaluation methods."""

    statlin = "statlin"
    time = "time"


_SPEEDS = "Speeds [km/h]: 60, 30,60,90 or 30:100:10 (inclusive). Default: "
VehicleOption = option(Path, "--vehicle", "Vehicle YAML (bodies, links, dampers). Default: the "
                       "paper's 7-DOF truck.", "Inputs", "PATH")
RoadOption = option(Path, "--road", "Road YAML (ISO 8608 class, method, dx). Default: class C, "
                    "method ou.", "Inputs", "PATH")
ConfigOption = option(Path, "--config", "Run-settings YAML (speeds, duration, method, ...). "
                      "Default: built-in.", "Inputs", "PATH")
SetOption = option(list[str], "--set", "Override any config field: dotted.path=value, e.g. "
                   "suspension.front.stiffness=380000, road.class=B, run.duration=20. "
                   "Repeatable.", "Inputs", "FIELD=VALUE")
SpeedsOption = option(str, "--speeds", _SPEEDS + "60.", "Run settings", "SPEEDS")
SweepSpeedsOption = option(str, "--speeds", _SPEEDS + "30:100:10.", "Run settings", "SPEEDS")
DurationOption = option(float, "--duration", "Simulated time per run, transient included [s]. "
                        "Default: 60.", "Run settings", "SECONDS")
TransientOption = option(float, "--transient", "Start-up time discarded before statistics "
                         "[s]. Default: 5.", "Run settings", "SECONDS")
StepOption = option(float, "--time-step", "RK4 step of the time method [s]. Default: 0.001 "
                    "(convergence study in tests/validation).", "Run settings", "SECONDS")
SeedOption = option(int, "--seed", "Seed of every random draw. Default: 0.", "Run settings", "N")
MethodOption = option(Method, "--method", "time: compiled RK4 of the nonlinear model; "
                      "frequency: exact linear solution; statlin: statistical linearisation. "
                      "Default: time.", "Run settings")
DampingOption = option(Damping, "--damping", "nonlinear (eq. 5 power law) or equivalent "
                       "(Table 1 linear). Default: nonlinear; equivalent for --method "
                       "frequency.", "Run settings")
AlgoOption = option(str, "--algo", "pso, cs, direct, ga, de, cmaes, a comma list, or all (the "
                    "paper's CS, DIRECT, GA and PSO). Default: all.", "Run settings", "NAMES")
ObjectiveOption = option(Objective, "--objective", "normalised (each fi over its original "
                         "value) or raw (SI sum). Default: normalised.", "Run settings")
BudgetOption = option(int, "--budget", "Model evaluations per algorithm. Default: 2000.",
                      "Run settings", "N")
WorkersOption = option(int, "--workers", "Local processes evaluating each batch of the "
                       "optimiser. Default: 1.", "Run settings", "N")
QuietOption = switch(["--quiet", "-q"], "Print only the result (stdout) and errors (stderr); "
                     "before or after the command: ride -q optimise ...")
VerboseOption = switch(["--verbose", "-v"], "Add timings to the notes and progress on stderr; "
                       "before or after the command: ride -v reproduce ...")
QuickOption = switch(["--quick"], "The same pipeline with small budgets and short runs (for "
                     "tests).", "Run settings")
ReproduceResumeOption = switch(["--resume"], "Continue the unfinished run in --out from its "
                               "last finished stage and the optimiser's checkpoint.", "Inputs")
ForceOption = switch(["--force"], "Replace files of the same names in DIRECTORY.")
JsonOption = switch(["--json"], "Print one JSON document on stdout and nothing else.", "Output")


# Options of one command (the shared ones above)
SimulateRealisationsOption = option(int, "--realisations", "Independent road realisations (time "
    "method); values are means with standard errors (*_se). Default: 1.", "Run settings", "N")
SimulateOutOption = option(Path, "--out", "Directory for simulate.csv and simulate.json (written as"
    " one unit).", "Output", "DIR")
SaveHistoriesOption = switch(["--save-histories"], "Also write DIR/histories.npz: the time "
    "histories of seat, bodies, suspensions, tyres and road (time method; needs --out).",
    "Output")
CompareRealisationsOption = option(int, "--realisations", "Road realisations shared by every "
    "time-domain model (paired errors). Default: 8.", "Run settings", "N")
CompareEquivalentAtOption = option(str, "--equivalent-at", "Stroke of the eq. (8) coefficients: "
    "amplitude=<m>,frequency=<Hz>. Default: "
    "amplitude=0.005,frequency=1.5 (or the run config's equivalent_at).", "Run settings", "STROKE")
CompareReferenceOption = option(Path, "--reference", "CSV of measured seat aw with columns "
    "'speed [km/h]' and 'aw_seat [m/s^2]', overlaid and compared.", "Inputs", "PATH")
CompareOutOption = option(Path, "--out", "Directory for compare-damping.csv/.json and the plots "
    "aw-vs-speed.png, damper-curves.png, equivalent-coefficient.png.", "Output", "DIR")
OptimiseConfigOption = option(Path, "--config", "Optimise YAML (variables and bounds, objective, "
    "budget, algorithm parameters). Default: eq. 23 with Table 2's bounds.", "Inputs", "PATH")
OptimiseRunOption = option(Path, "--run", "Run-settings YAML (duration, time step, seed) of the "
    "time evaluations.", "Inputs", "PATH")
OptimiseSpeedsOption = option(str, "--speeds", "Objective speeds [km/h]: 60, 40,60,80 or "
    "30:100:10; the objective is their mean. Default: 60.", "Run settings", "SPEEDS")
OptimiseMethodOption = option(ObjectiveMethod, "--method", "statlin (deterministic, fast) or time "
    "(nonlinear RK4 on frozen roads). Default: statlin.", "Run settings")
OptimiseRealisationsOption = option(int, "--realisations", "Frozen roads of the time objective. "
    "Default: 1.", "Run settings", "N")
OptimiseFinalRealisationsOption = option(int, "--final-realisations", "Roads of the final "
    "time-domain re-evaluation. Default: 8.", "Run settings", "N")
OptimiseOutOption = option(Path, "--out", "Directory for table3.csv/.json, convergence.csv/.png, "
    "constraints.csv, best-<algo>.yaml and the checkpoints.", "Output", "DIR")
OptimiseResumeOption = option(Path, "--resume", "Continue the interrupted run in this directory "
    "(its settings come from DIR/run.json).", "Inputs", "DIR")
SweepDesignOption = option(list[Path], "--design", "Vehicle YAML of a compared design, e.g. "
    "results/optimise/best-pso.yaml; repeatable: each against the original (one is labelled "
    "Optimized, several by their file names). Default: the original only.", "Inputs", "PATH")
SweepRealisationsOption = option(int, "--realisations", "Road realisations shared by all designs "
    "(paired fall ratios). Default: 8.", "Run settings", "N")
SweepPsdSpeedOption = option(float, "--psd-speed", "Speed of the seat-acceleration PSD panel "
    "[km/h]. Default: 60, or the middle speed.", "Output", "KMH")
SweepOutOption = option(Path, "--out", "Directory for table4.csv, table4.json and "
    "f-vs-speed.png.", "Output", "DIR")
ReproduceConfigOption = option(Path, "--config", "Optimise YAML of the optimisation stage "
    "(variables and bounds, objective, budget). Default: eq. 23 with Table 2's "
    "bounds.", "Inputs", "PATH")
ReproduceRealisationsOption = option(int, "--realisations", "Road realisations of compare-damping "
    "and sweep. Default: 8.", "Run settings", "N")
RoadClassOption = option(str, "--class", "ISO 8608 class A-H. Default: C (or the road "
    "YAML's).", "Run settings", "CLASS")
RoadLengthOption = option(float, "--length", "Profile length [m]. Default: what a 60 s run at the "
    "fastest speed needs.", "Run settings", "METRES")
RoadDxOption = option(float, "--dx", "Sample spacing [m]. Default: 0.01.", "Run settings",
    "METRES")
RoadMethodOption = option(RoadMethod, "--method", "ou (eq. 3, exact discretisation) or spectral "
    "(random-phase harmonics). Default: ou.", "Run settings")
RoadOutOption = option(Path, "--out", "Directory for road.csv ('distance [m],elevation [m]'). "
    "Default: the CSV on standard output.", "Output", "DIR")


# ride sensitivity
class SensitivityMethod(StrEnum):
    """Global sensitivity methods."""

    sobol = "sobol"
    morris = "morris"


SensitivityMethodOption = option(SensitivityMethod, "--method", "sobol (first- and total-order "
    "indices, Saltelli sampling, bootstrap intervals) or morris (elementary-effects screening, "
    "cheaper). Default: sobol.", "Run settings")
SensitivityConfigOption = option(Path, "--config", "Optimise YAML: its variables and bounds are "
    "the box, its objective terms and speeds the responses; or pareto YAML: its variables, and "
    "the responses its objectives name, at its speeds. Default: eq. 23 with Table 2's bounds.",
    "Inputs", "PATH")
SensitivitySamplesOption = option(int, "--samples", "Sobol: base sample N, a power of 2 (N (d + "
    "2) evaluations for d variables); morris: trajectories (N (d + 1)). Default: 512 (sobol), "
    "64 (morris).", "Run settings", "N")
SensitivityOutOption = option(Path, "--out", "Directory for sensitivity.csv, sensitivity.json "
    "and sensitivity.png (written as one unit).", "Output", "DIR")
SensitivityDesignOption = option(Path, "--design", "Vehicle YAML of a design, e.g. an optimum "
    "results/optimise/best-pso.yaml: adds its active bounds and the local elasticity of each "
    "term to each variable (active-bounds.csv).", "Inputs", "PATH")

# ride pareto
class ParetoAlgorithm(StrEnum):
    """Multi-objective algorithms (pymoo)."""

    auto = "auto"
    nsga2 = "nsga2"
    nsga3 = "nsga3"


ParetoConfigOption = option(Path, "--config", "Pareto YAML (variables and bounds, objectives, "
    "constraints kept, budget). Default: configs/pareto-wide.yaml, the eight variables in a "
    "wide box.", "Inputs", "PATH")
ParetoObjectivesOption = option(str, "--objectives", "Objectives, each minimised: response keys "
    "(aw_seat, sws_front, dtl_rear, ...; the mean over the speeds, or aw_seat@80 at one), a + "
    "sums parts of one unit. Default: aw_seat,sws_front+sws_rear,dtl_front+dtl_rear.",
    "Run settings", "KEYS")
ParetoSpeedsOption = option(str, "--speeds", "Objective speeds [km/h]: 60, 40,60,80 or "
    "30:100:10; an objective is their mean unless it names one (aw_seat@80). Default: 60.",
    "Run settings", "SPEEDS")
ParetoMethodOption = option(Method, "--method", "statlin, time (frozen roads) or frequency "
    "(exact linear; needs --damping equivalent). Default: statlin.", "Run settings")
ParetoDampingOption = option(Damping, "--damping", "nonlinear (the damper laws) or equivalent "
    "(the links' linear damping). Default: nonlinear.", "Run settings")
ParetoRealisationsOption = option(int, "--realisations", "Frozen roads of the time method. "
    "Default: 1.", "Run settings", "N")
ParetoBudgetOption = option(int, "--budget", "Model evaluations, exactly. Default: 2000.",
                            "Run settings", "N")
ParetoPopulationOption = option(int, "--population", "Designs per generation. Default: 40.",
                                "Run settings", "N")
ParetoAlgorithmOption = option(ParetoAlgorithm, "--algorithm", "nsga2, nsga3 or auto (NSGA-III "
    "for 3+ objectives). Default: auto.", "Run settings")
ParetoOutOption = option(Path, "--out", "Directory for pareto.csv/.json, evaluations.csv, "
    "pareto.png, convergence.csv/.png, design-<k>.yaml and the checkpoint.", "Output", "DIR")
ParetoResumeOption = option(Path, "--resume", "Continue the interrupted run in this directory "
    "(its settings come from DIR/pareto-run.json).", "Inputs", "DIR")
ParetoCompareOption = option(list[Path], "--compare", "Vehicle YAML of a design to mark on the "
    "front, e.g. results/optimise/best-pso.yaml (the weighted-sum optimum); evaluated like "
    "every design. Repeatable.", "Inputs", "PATH")

# ride sensitivity --resume
SensitivityResumeOption = option(Path, "--resume", "Continue the interrupted run in this "
    "directory (its settings come from DIR/sensitivity-run.json).", "Inputs", "DIR")

# ride frf
FrfSpeedOption = option(float, "--speed", "Speed [km/h] of the road input's delay and PSD (and "
    "of statlin's linearisation). Default: 60.", "Run settings", "KMH")
FrfDampingOption = option(Damping, "--damping", "equivalent (the links' linear coefficients, "
    "Table 1) or nonlinear (eq. 5 dampers linearised by statlin at --speed on the road). "
    "Default: equivalent.", "Run settings")
FrfDesignOption = option(list[Path], "--design", "Vehicle YAML of a design to overlay on the "
    "original, e.g. results/optimise/best-pso.yaml, labelled by its file's stem. Repeatable.",
    "Inputs", "PATH")
FrfFrequenciesOption = option(str, "--frequencies", "Log-spaced grid LOW:HIGH:POINTS [Hz]. "
    "Default: 0.1:80:200.", "Run settings", "GRID")
FrfOutOption = option(Path, "--out", "Directory for frf.csv (a row per design and frequency: "
    "gain, phase, PSD of each response), frf.json and frf.png.", "Output", "DIR")

# ride modes
ModesDampingOption = option(Damping, "--damping", "equivalent (each link's linear damping "
    "coefficient) or nonlinear (statistical linearisation of the dampers at --speed on the "
    "road). Default: equivalent.", "Run settings")
ModesSpeedOption = option(float, "--speed", "Speed of the linearisation of --damping nonlinear "
    "[km/h]. Default: 60.", "Run settings", "KMH")
ModesOutOption = option(Path, "--out", "Directory for modes.csv, damped-modes.csv, "
    "mode-shapes.csv, modes.json and modes.png (the shapes on the side view).", "Output", "DIR")

# ride damper fit, ride damper plot
class DamperLaw(StrEnum):
    """Damper laws a bench fit knows."""

    power = "power"
    textbook = "textbook"
    linear = "linear"


class DamperVelocityUnit(StrEnum):
    """Velocity units of a fitted power law's parameters."""

    mm_s = "mm/s"
    m_s = "m/s"


DamperLawOption = option(DamperLaw, "--law", "power (eq. 5: c1, c2, c3), textbook (c, eta, n: "
    "the same curve) or linear (c). Default: power.", "Run settings")
DamperVelocityUnitOption = option(DamperVelocityUnit, "--velocity-unit", "Velocity unit of the "
    "fitted power law's parameters (the vehicle config's velocity_unit). Default: mm/s, the "
    "paper's.", "Run settings")
DamperBleedOption = option(float, "--v-bleed", "Bleed velocity of the power laws, in "
    "--velocity-unit: linear below it (spec section 3). Default: 1 mm/s.", "Run settings",
    "VELOCITY")
DamperFitOutOption = option(Path, "--out", "Directory for fit.csv, fit.json, fit.png (data vs "
    "fit, residuals) and damper.yaml (the vehicle-config fragment).", "Output", "DIR")
DamperMaxVelocityOption = option(float, "--max-velocity", "Half-width of the velocity range "
    "drawn [m/s]. Default: 1.", "Run settings", "M/S")
DamperPlotOutOption = option(Path, "--out", "Directory for dampers.png, dampers.csv (the force "
    "table) and dampers.json.", "Output", "DIR")

# --executor, --scheduler (optimise, pareto, sensitivity, reproduce, sweep, compare-damping)
class Executor(StrEnum):
    """Where batches of designs are evaluated."""

    serial = "serial"
    processes = "processes"
    dask = "dask"


ExecutorOption = option(Executor, "--executor", "serial (this process), processes (--workers "
    "local processes, else one per core) or dask (a Dask cluster: --scheduler's, else one on "
    "this machine); "
    "the results are the same to the bit. Default: processes with --workers > 1, dask with "
    "--scheduler, else serial, with optimise's algorithms and reproduce's independent stages "
    "side by side, one process per core (--executor serial keeps them in turn).",
    "Run settings")
SchedulerOption = Annotated[str | None, typer.Option(
    "--scheduler", show_default=False,
    help=help_text("Address of a running Dask scheduler, e.g. tcp://head-node:8786 (implies "
                   "--executor dask). Default: the environment's RIDE_SCHEDULER, unless "
                   "--executor serial or processes is given; else none."),
    rich_help_panel="Run settings", metavar="ADDRESS")]

"""``ride modes`` as a library function: the vehicle's undamped and damped natural modes.

The undamped modes (``K phi = omega^2 M phi``) are the rows; each is paired with the
oscillating damped mode of the equivalent-linear model whose shape it matches best (mass-
weighted MAC), whose damped frequency and damping ratio the row carries. Every damped mode,
overdamped ones included, is in the section ``damped_modes``; the undamped shapes in ``shapes``
(and drawn on the vehicle's side view by :meth:`ModesResult.plot`).

The damping: ``equivalent`` (default) uses each link's ``damping`` coefficient (or eq. 8 at
``run.equivalent_at``); ``nonlinear`` linearises the nonlinear dampers by statistical
linearisation (:mod:`ridecli.solvers.statlin`) at the one run speed on the configured road and
uses the converged ``c_eq``. Output files (:func:`write_outputs`): ``modes.csv``,
``damped-modes.csv``, ``mode-shapes.csv``, ``modes.json`` and ``modes.png``, as one unit.
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace
from typing import ClassVar

import numpy as np

from ridecli import config as configuration
from ridecli import modal as analysis
from ridecli.errors import ConfigError
from ridecli.responses import evaluate
from ridecli.studies.events import stationary_road
from ridecli.studies.records import statlin_records
from ridecli.studies.results import STATLIN_UNITS, Result, csv_columns, snake
from ridecli.vehicle import assemble, with_equivalent_damping

#: Kinetic energy share of the dominant coordinate below which a mode's name adds the next
#: coordinate's ("cab heave / frame pitch"): below a half, no one motion is most of the mode.
SHARED = 0.5

#: The command's defaults of the built-in run config: the links' equivalent coefficients.
RUN_DEFAULTS = {"damping": "equivalent"}

DESCRIPTIONS = {
    "mode": "undamped mode number, by ascending frequency",
    "name": "the dominant body and motion: heave (hop on a tyre, bounce on a suspension) or "
            "pitch; with the next one after a / when the dominant has less than half the "
            "kinetic energy",
    "dof": "the coordinate with the largest share of the mode's kinetic energy",
    "frequency": "undamped natural frequency, K phi = omega^2 M phi",
    "damped_frequency": "Im(lambda) / 2 pi of the paired damped mode",
    "damping_ratio": "-Re(lambda) / |lambda| of the paired damped mode",
    "mac": "mass-weighted modal assurance criterion between the undamped shape and its damped "
           "mode's (1: the same shape)",
    "dominant_share": "share of the kinetic energy in the dominant coordinate",
    "energy": "share of the mode's kinetic energy m_i |phi_i|^2 in each body's coordinates",
}

#: Units of the records of ``damped_modes``, besides each body's energy share.
DAMPED_UNITS = {"mode": None, "kind": None, "name": None, "dof": None, "body": None,
                "natural_frequency": "Hz", "damped_frequency": "Hz", "damping_ratio": "-",
                "decay_rate": "1/s", "undamped_mode": None}

#: Units of the records of ``bodies`` (the side view the shapes are drawn on).
BODY_UNITS = {"body": None, "x": "m", "x_min": "m", "x_max": "m", "level": None}

#: Units of the records of ``shapes`` (each record's own ``unit``: m for heave, rad for pitch).
SHAPE_UNITS = {"mode": None, "dof": None, "body": None, "motion": None, "amplitude": None,
               "unit": None}


@dataclass
class ModesResult(Result):
    """``ride modes``: one row per undamped mode, with its damped mode.

    Attributes
    ----------
    damping : str
        ``equivalent`` or ``nonlinear`` (statlin's coefficients at ``speed_kmh``).
    speed_kmh : float or None
        The speed of the linearisation (``nonlinear`` only) [km/h].
    descriptions : dict
        Row key -> what it is.
    damped_modes : list of dict
        Every mode of the state matrix by ``|lambda|``: ``mode``, ``kind`` (``oscillating`` or
        ``overdamped``), ``name``, ``dof``, ``body``, ``natural_frequency`` and
        ``damped_frequency`` [Hz] and ``damping_ratio`` [-] (None when overdamped),
        ``decay_rate`` [1/s], ``undamped_mode`` (the row it is paired with, or None) and the
        energy shares ``energy_<body>`` [-].
    shapes : list of dict
        Per undamped mode and coordinate: ``mode``, ``dof``, ``body``, ``motion``,
        ``amplitude`` and its ``unit`` (``m``, ``rad``), scaled so that the largest
        displacement of any body's centre or link point is 1 m.
    bodies : list of dict
        ``body``, ``x``, ``x_min``, ``x_max`` [m] (centre, extent of its link points) and
        ``level`` (links from the road, for the side view).
    statlin : list of dict or None
        ``speed_kmh``, ``link``, ``c_eq`` [N s/m], ``sigma_v`` [m/s] (``nonlinear``).
    equivalent_damping : list of dict or None
        ``link``, ``damping`` [N s/m] from eq. (8) at ``run.equivalent_at``.
    """

    command: ClassVar[str] = "modes"

    damping: str = "equivalent"
    speed_kmh: float | None = None
    descriptions: dict = field(default_factory=dict)
    damped_modes: list = field(default_factory=list)
    shapes: list = field(default_factory=list)
    bodies: list = field(default_factory=list)
    statlin: list | None = None
    equivalent_damping: list | None = None

    def header(self):
        head = {"damping": self.damping, "descriptions": self.descriptions}
        if self.speed_kmh is not None:
            head["speed_kmh"] = self.speed_kmh
        return head

    def sections(self):
        energy = {key: unit for key, unit in self.units.items() if key.startswith("energy_")}
        return {"damped_modes": (self.damped_modes, {**DAMPED_UNITS, **energy}),
                "shapes": (self.shapes, SHAPE_UNITS),
                "bodies": (self.bodies, BODY_UNITS),
                "statlin": (self.statlin, STATLIN_UNITS),
                "equivalent_damping": (self.equivalent_damping, {"damping": "N s/m"})}

    def plot(self):
        from ridecli.output import modes_plot

        return modes_plot.modes_figure(self)


def _linearised(setup, vehicle, notes):
    """The vehicle with statlin's ``c_eq`` at the run's one speed as the links' damping, and
    statlin's records (None when the vehicle has no nonlinear damper)."""
    speeds = setup.run.speeds
    if len(speeds) != 1:
        raise ConfigError(f"{setup.source_of('run', 'speeds')}: [speeds] expected one speed "
                          f"(damping nonlinear linearises the dampers at one), got "
                          f"{len(speeds)}")
    settings = replace(configuration.to_run(setup.run), method="statlin", realisations=1)
    evaluation = evaluate([vehicle], stationary_road(setup), settings)
    if "c_eq" not in evaluation.info:
        notes.append("damping nonlinear: the vehicle has no nonlinear damper; the links' "
                     "damping coefficients are used")
        return vehicle, None
    coefficients = dict(zip(evaluation.info["nonlinear_links"], evaluation.info["c_eq"][0, 0],
                            strict=True))
    return analysis.with_link_damping(vehicle, coefficients), statlin_records(evaluation, speeds)


def _energy_shares(mode, bodies_of_dofs, keys):
    """A mode's kinetic energy share per body, by its ``energy_<body>`` key [-]."""
    shares = dict.fromkeys(keys.values(), 0.0)
    for share, body in zip(mode.energy, bodies_of_dofs, strict=True):
        shares[keys[body]] += float(share)
    return shares


def modes(setup):
    """``ride modes``: the undamped and damped modes of the setup's vehicle.

    Parameters
    ----------
    setup : Setup
        Its run config's ``damping`` (``equivalent`` or ``nonlinear``) and, for
        ``nonlinear``, its one speed and the road.

    Returns
    -------
    ModesResult
    """
    vehicle = configuration.to_vehicle(setup.vehicle)
    notes, statlin, derived, speed = [], None, None, None
    if setup.run.damping == "nonlinear":
        vehicle, statlin = _linearised(setup, vehicle, notes)
        speed = float(setup.run.speeds[0])
    elif any(override.section == "run" and override.path[:1] == ("speeds",)
             for override in setup.overrides):
        notes.append("the speed applies to damping nonlinear only (statistical "
                     "linearisation); the equivalent model's modes do not depend on it")
    if setup.run.damping != "nonlinear" and (
            setup.sources.get("road", "built-in road config") != "built-in road config"
            or any(override.section == "road" for override in setup.overrides)):
        notes.append("the road applies to damping nonlinear only (statistical "
                     "linearisation); the equivalent model's modes do not depend on it")
    if setup.run.damping == "equivalent" and setup.run.equivalent_at is not None:
        stroke = setup.run.equivalent_at
        vehicle, derived = with_equivalent_damping(vehicle, stroke.amplitude, stroke.frequency)
    assembly = assemble(vehicle, "equivalent")
    undamped = analysis.undamped_modes(assembly)
    damped = analysis.damped_modes(assembly)
    pairs = analysis.pair_modes(assembly.mass, undamped, damped)
    words = analysis.coordinate_words(vehicle, assembly.dof_names)
    body_of = [body for body, _, _ in words]
    keys = {body.name: f"energy_{snake(body.name)}" for body in vehicle.bodies}
    paired_row = {j: i + 1 for i, (j, _) in enumerate(pairs) if j is not None}

    def identity(mode):
        body, _, name = words[mode.dominant]
        if mode.energy[mode.dominant] < SHARED:  # no coordinate holds most: name the next too
            name += " / " + words[int(np.argsort(mode.energy)[-2])][2]
        return {"name": name, "dof": assembly.dof_names[mode.dominant], "body": body}

    rows, shapes = [], []
    for number, (mode, (j, assurance)) in enumerate(zip(undamped, pairs, strict=True), 1):
        partner = damped[j] if j is not None else None
        rows.append({"mode": number, **identity(mode),
                     "frequency": mode.natural_frequency,
                     "damped_frequency": None if partner is None else partner.damped_frequency,
                     "damping_ratio": None if partner is None else partner.damping_ratio,
                     "mac": assurance,
                     "dominant_share": float(mode.energy[mode.dominant]),
                     **_energy_shares(mode, body_of, keys)})
        scaled = analysis.scale_to_points(mode.shape, assembly.dof_names, vehicle)
        shapes += [{"mode": number, "dof": dof, "body": body, "motion": motion,
                    "amplitude": float(value), "unit": "m" if motion == "heave" else "rad"}
                   for dof, (body, motion, _), value in zip(assembly.dof_names, words, scaled,
                                                             strict=True)]
    damped_records = [{"mode": j + 1, "kind": "oscillating" if mode.oscillating else
                       "overdamped", **identity(mode),
                       "natural_frequency": mode.natural_frequency,
                       "damped_frequency": mode.damped_frequency,
                       "damping_ratio": mode.damping_ratio, "decay_rate": mode.decay_rate,
                       "undamped_mode": paired_row.get(j),
                       **_energy_shares(mode, body_of, keys)}
                      for j, mode in enumerate(damped)]
    if any(not mode.oscillating for mode in damped):
        notes.append("overdamped modes (real eigenvalues) have a decay rate and no frequency; "
                     "they are listed in damped_modes")
    unpaired = [row["mode"] for row in rows if row["damped_frequency"] is None]
    if unpaired:
        notes.append(f"undamped mode(s) {', '.join(map(str, unpaired))} have no oscillating "
                     "damped mode left: the damping makes them overdamped")
    extents = analysis.body_extents(vehicle)
    levels = analysis.body_levels(vehicle)
    units = {"mode": None, "name": None, "dof": None, "body": None, "frequency": "Hz",
             "damped_frequency": "Hz", "damping_ratio": "-", "mac": "-",
             "dominant_share": "-", **dict.fromkeys(keys.values(), "-")}
    return ModesResult(
        config=setup.documents, seed=setup.run.seed, units=units, rows=rows, notes=notes,
        damping=setup.run.damping, speed_kmh=speed, descriptions=DESCRIPTIONS,
        damped_modes=damped_records, shapes=shapes,
        bodies=[{"body": body.name, "x": body.x, "x_min": extents[body.name][0],
                 "x_max": extents[body.name][1], "level": levels[body.name]}
                for body in vehicle.bodies],
        statlin=statlin,
        equivalent_damping=None if derived is None else [
            {"link": link, "damping": value} for link, value in derived.items()])


def write_outputs(result, out):
    """``modes.csv``, ``damped-modes.csv``, ``mode-shapes.csv``, ``modes.json`` and
    ``modes.png`` of a :class:`ModesResult`, as one unit."""
    from ridecli.output import directories, modes_plot, plots, storage

    damped_units = result.sections()["damped_modes"][1]
    files = {"modes.csv": storage.csv_text(result.rows, csv_columns(result.units)),
             "damped-modes.csv": storage.csv_text(result.damped_modes,
                                                  csv_columns(damped_units)),
             "mode-shapes.csv": storage.csv_text(result.shapes, csv_columns(SHAPE_UNITS)),
             "modes.json": storage.json_text(result.to_dict()),
             "modes.png": plots.png(modes_plot.modes_figure(result))}
    directories.commit(out, "modes", files)

"""``ride simulate``, ``ride compare-damping`` and ``ride sweep``: the vehicle driven at
speeds over random roads (registered on the app by :mod:`ridecli.cli.app`)."""

from __future__ import annotations

import typer

from ridecli.cli import options
from ridecli.cli.invocation import _console, _json, _reporter
from ridecli.cli.running import claim, reports_errors
from ridecli.studies import settings


@reports_errors
def simulate(
    vehicle: options.VehicleOption = None,
    road: options.RoadOption = None,
    config: options.ConfigOption = None,
    speeds: options.SpeedsOption = None,
    duration: options.DurationOption = None,
    transient: options.TransientOption = None,
    time_step: options.StepOption = None,
    seed: options.SeedOption = None,
    realisations: options.SimulateRealisationsOption = None,
    method: options.MethodOption = None,
    damping: options.DampingOption = None,
    set_: options.SetOption = None,
    json_output: options.JsonOption = False,
    out: options.SimulateOutOption = None,
    save_histories: options.SaveHistoriesOption = False,
):
    """Simulate the vehicle on a random road: seat comfort, working space, tyre load per speed."""
    arguments = dict(locals())
    from ridecli import studies
    from ridecli.cli import render

    if save_histories and out is None:
        raise typer.BadParameter("--save-histories writes DIR/histories.npz: give --out DIR")
    with _reporter() as report:
        setup = studies.load_setup(vehicle, road, config, set_ or (),
                                 options=settings.overrides("simulate", arguments))
        if out is not None:
            claim(out)
        with report.timed("simulate"):
            result = studies.simulate(setup, histories=save_histories)
        if out is not None:
            from ridecli.studies import writers  # only when writing: it loads the plots

            writers.write_simulate(result, out)
            report.say(f"wrote {out / 'simulate.csv'} and {out / 'simulate.json'}" + (
                f" and {out / 'histories.npz'}" if save_histories else ""))
        if json_output:  # its notes are in it
            return _json(result.to_dict())
        for note in result.notes:
            report.note(note)
        console = _console()
        render.show(console, f"ride simulate: {setup.vehicle.name or 'vehicle'}, method "
                    f"{result.method}, damping {result.damping}, "
                    f"{result.realisations} realisation(s)",
                    render.simulate_columns(result), result.rows)
        if result.constraints:
            sampled = any(c.get("standard_error") is not None for c in result.constraints)
            console.print()
            render.show(console, "constraints (eqs. 24-26" + (
                "; value ± 1 SE over the roads, uncertain within 2 SE)" if sampled else ")"),
                render.constraint_columns(), result.constraints)
        if result.shocks:
            from ridecli.cli.events import shock_columns

            console.print()
            render.show(console, "shocks (ISO 2631-1 6.3: MTVV, the largest 1 s running "
                        "RMS, and VDV; * beyond MTVV/aw 1.5 or VDV/(aw T^1/4) 1.75, where aw "
                        "underestimates the shocks)",
                        shock_columns(result), result.shocks, index=2)


@reports_errors
def compare_damping(
    vehicle: options.VehicleOption = None,
    road: options.RoadOption = None,
    config: options.ConfigOption = None,
    speeds: options.SweepSpeedsOption = None,
    duration: options.DurationOption = None,
    transient: options.TransientOption = None,
    time_step: options.StepOption = None,
    seed: options.SeedOption = None,
    realisations: options.CompareRealisationsOption = None,
    equivalent_at: options.CompareEquivalentAtOption = None,
    reference: options.CompareReferenceOption = None,
    executor: options.ExecutorOption = None,
    scheduler: options.SchedulerOption = None,
    set_: options.SetOption = None,
    json_output: options.JsonOption = False,
    out: options.CompareOutOption = None,
):
    """Nonlinear dampers against their linear equivalents per speed (the paper's Figure 7)."""
    arguments = dict(locals())
    from ridecli import config as configuration
    from ridecli import studies
    from ridecli.cli import render

    with _reporter() as report:
        stroke = (configuration.parse_stroke(equivalent_at) if equivalent_at is not None
                  else None)
        setup = studies.load_setup(vehicle, road, config, set_ or (),
                                 run_defaults=studies.SWEEP_DEFAULTS,
                                 options=settings.overrides("compare-damping", arguments))
        if out is not None:
            claim(out)
        with report.timed("compare-damping"):
            result = studies.compare_damping(setup, stroke, reference)
        if out is not None:
            from ridecli.studies import writers  # only when writing: it loads the plots

            writers.write_compare_damping(setup, result, out)
            report.say(f"wrote {out}/compare-damping.csv, .json and the plots")
        if json_output:  # its notes are in it
            return _json(result.to_dict())
        for note in result.notes:
            report.note(note)
        console = _console()
        stroke_used = result.stroke
        render.show(console, f"ride compare-damping: {setup.vehicle.name or 'vehicle'}, "
                    f"{result.realisations} realisation(s) shared by the time-domain "
                    f"models (±1 SE; ratios paired); eq. (8) at "
                    f"{stroke_used['amplitude'] * 1e3:g} mm, "
                    f"{stroke_used['frequency']:g} Hz",
                    render.comparison_columns(result), result.rows, index=2,
                    section=lambda row: row["speed_kmh"])
        if result.reference_deviation is not None:
            console.print("RMS deviation of aw_seat from the reference [m/s^2]: " + ", ".join(
                f"{d['model']} {d['rms_deviation']:.3g}" for d in result.reference_deviation),
                markup=False, highlight=False)


@reports_errors
def sweep(
    vehicle: options.VehicleOption = None,
    road: options.RoadOption = None,
    config: options.ConfigOption = None,
    design: options.SweepDesignOption = None,
    speeds: options.SweepSpeedsOption = None,
    duration: options.DurationOption = None,
    transient: options.TransientOption = None,
    time_step: options.StepOption = None,
    seed: options.SeedOption = None,
    realisations: options.SweepRealisationsOption = None,
    method: options.MethodOption = None,
    damping: options.DampingOption = None,
    psd_speed: options.SweepPsdSpeedOption = None,
    executor: options.ExecutorOption = None,
    scheduler: options.SchedulerOption = None,
    set_: options.SetOption = None,
    json_output: options.JsonOption = False,
    out: options.SweepOutOption = None,
):
    """The original (and compared designs) at every speed: the paper's Table 4 and Figure 10."""
    arguments = dict(locals())
    from ridecli import studies
    from ridecli.cli import render

    with _reporter() as report:
        setup = studies.load_setup(vehicle, road, config, set_ or (),
                                 run_defaults=studies.SWEEP_DEFAULTS,
                                 options=settings.overrides("sweep", arguments))
        if out is not None:
            claim(out)
        with report.timed("sweep"):
            result = studies.sweep(setup, design or None, psd_speed)
        if out is not None:
            from ridecli.studies import writers  # only when writing: it loads the plots

            writers.write_sweep(result, out)
            report.say(f"wrote {out}/table4.csv, table4.json and f-vs-speed.png")
        if json_output:  # its notes are in it
            return _json(result.to_dict())
        for note in result.notes:
            report.note(note)
        render.show(_console(), render.table4_title(result), render.table4_columns(result),
                    render.table4_rows(result), index=2,
                    section=lambda row: row["quantity"])

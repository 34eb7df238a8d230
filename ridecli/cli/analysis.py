"""``ride frf`` and ``ride modes``: a vehicle's transfer functions and natural modes
(registered on the app by :mod:`ridecli.cli.app`)."""

from __future__ import annotations

from ridecli.cli import options
from ridecli.cli.invocation import _console, _json, _reporter
from ridecli.cli.running import claim, reports_errors
from ridecli.studies import settings


@reports_errors
def frf(
    vehicle: options.VehicleOption = None,
    road: options.RoadOption = None,
    design: options.FrfDesignOption = None,
    speed: options.FrfSpeedOption = None,
    damping: options.FrfDampingOption = None,
    frequencies: options.FrfFrequenciesOption = None,
    set_: options.SetOption = None,
    json_output: options.JsonOption = False,
    out: options.FrfOutOption = None,
):
    """Transfer functions and response PSDs from the road to seat, working space and tyre
    load, designs overlaid: which frequencies a design improves."""
    arguments = dict(locals())
    from ridecli import studies
    from ridecli.cli import frequency_response as shown
    from ridecli.cli import render
    from ridecli.studies import frequency_response as study

    with _reporter() as report:
        grid = study.parse_frequencies(frequencies) if frequencies is not None else None
        setup = studies.load_setup(vehicle, road, None, set_ or (),
                                   run_defaults=study.FRF_DEFAULTS,
                                   options=settings.overrides("frf", arguments), study="frf")
        if out is not None:
            claim(out)
        with report.timed("frf"):
            result = study.frequency_response(setup, design or (), grid)
        if out is not None:
            study.write_outputs(result, out)
            report.say(f"wrote {out}/frf.csv, frf.json and frf.png")
        if json_output:  # its notes are in it
            return _json(result.to_dict())
        for note in result.notes:
            report.note(note)
        render.show(_console(), shown.title(result, setup.vehicle.name),
                    shown.summary_columns(), result.summary, index=2,
                    section=lambda row: row["design"])


@reports_errors
def modes(
    vehicle: options.VehicleOption = None,
    road: options.RoadOption = None,
    damping: options.ModesDampingOption = None,
    speed: options.ModesSpeedOption = None,
    set_: options.SetOption = None,
    json_output: options.JsonOption = False,
    out: options.ModesOutOption = None,
):
    """Natural modes: undamped and damped frequencies, damping ratios, shapes, energy shares."""
    arguments = dict(locals())
    from ridecli import studies
    from ridecli.cli import modes as render_modes
    from ridecli.studies import modes as study

    with _reporter() as report:
        setup = studies.load_setup(vehicle, road, None, set_ or (),
                                   run_defaults=study.RUN_DEFAULTS,
                                   options=settings.overrides("modes", arguments),
                                   study="modes")
        if out is not None:
            claim(out)
        with report.timed("modes"):
            result = study.modes(setup)
        if out is not None:
            study.write_outputs(result, out)
            report.say(f"wrote {out}/modes.csv, damped-modes.csv, mode-shapes.csv, modes.json "
                       "and modes.png")
        if json_output:  # its notes are in it
            return _json(result.to_dict())
        for note in result.notes:
            report.note(note)
        render_modes.show(_console(), result, setup.vehicle.name or "vehicle")

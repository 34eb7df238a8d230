"""``ride warmup``, ``ride road`` and ``ride init``: the kernel compiled, the road exported,
the templates written (registered on the app by :mod:`ridecli.cli.app`)."""

from __future__ import annotations

import sys
from typing import Annotated

import typer

from ridecli.cli import options
from ridecli.cli.invocation import _reporter
from ridecli.cli.running import claim, reports_errors
from ridecli.studies import settings


@reports_errors
def warmup():
    """Compile the simulation kernel now (once per install; later runs load it from the cache)."""
    from ridecli.solvers import time as time_solver

    with _reporter() as report:
        seconds = time_solver.warmup()
        report.say(f"simulation kernel ready in {seconds:.1f} s")


@reports_errors
def road(
    road_file: options.RoadOption = None,
    set_: options.SetOption = None,
    road_class: options.RoadClassOption = None,
    length: options.RoadLengthOption = None,
    dx: options.RoadDxOption = None,
    method: options.RoadMethodOption = None,
    seed: options.SeedOption = None,
    out: options.RoadOutOption = None,
):
    """Export the road profile the simulator drives over (CSV distance, elevation)."""
    arguments = dict(locals())
    from ridecli import studies
    from ridecli.output import directories, storage

    with _reporter() as report:
        setup = studies.load_setup(None, road_file, None, set_ or (),
                                 options=settings.overrides("road", arguments), study="road")
        if out is not None:
            claim(out)
        distance, elevation = studies.road_profile(setup)
        rows = [{"d": float(d), "e": float(e)} for d, e in zip(distance, elevation, strict=True)]
        text = storage.csv_text(rows, [("d", "distance [m]"), ("e", "elevation [m]")])
        if out is None:
            sys.stdout.write(text)
            return
        directories.commit(out, "road", {"road.csv": text})
        report.say(f"wrote {out / 'road.csv'} ({distance.size} points, "
                   f"dx = {setup.road.dx} m)")


@reports_errors
def init(
    directory: Annotated[str, typer.Argument(
        help="Directory for the templates (created if missing).", show_default=False,
        metavar="DIR")],
    force: options.ForceOption = False,
):
    """Write the shipped configs (vehicles, roads, run settings, optimise) as templates to edit."""
    from ridecli.cli import templates

    with _reporter() as report:
        for path, use in templates.write(directory, force):
            report.say(f"wrote {path}  ({use})")

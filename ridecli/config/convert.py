"""Validated configs -> the numeric objects the solvers use, converting units once: speeds
from km/h to m/s, dampers' velocities to m/s, positions relative to a body to global ones.

The model modules are imported when a conversion needs them, so that reading and validating
a config loads neither the solvers nor the road's signal processing.
"""

from __future__ import annotations

from ridecli.config.vehicle import ROAD_BODY


def to_damper(law):
    """Numeric damper law (SI) of a link's ``damper`` config, None for none."""
    return None if law is None else law.to_damper()


def _point(point, bodies, below=None):
    """Numeric point: global x from x, from an offset, under ``below`` [m], or the centre."""
    from ridecli.vehicle import Point

    body = None if point.body == ROAD_BODY else point.body
    if point.x is not None:
        return Point(body, float(point.x))
    if point.offset is not None and body is not None:
        return Point(body, float(bodies[body].x + point.offset))
    if below is not None:
        return Point(body, float(below))
    return Point(body, float(bodies[body].x))


def to_vehicle(config):
    """Convert a validated :class:`VehicleConfig` into a numeric :class:`Vehicle`."""
    from ridecli.vehicle import Body, Link, Vehicle

    bodies = {}
    for name, body in config.bodies.items():
        x = body.x + (config.bodies[body.relative_to].x if body.relative_to else 0.0)
        bodies[name] = Body(name, body.mass, x, body.pitch_inertia)
    links = []
    for group, name, link in config.named_links():
        upper = _point(link.upper, bodies)
        lower = _point(link.lower, bodies, below=upper.x)
        links.append(
            Link(
                name=f"{group}.{name}",
                role=group,
                upper=upper,
                lower=lower,
                stiffness=link.stiffness,
                damping=link.damping,
                damper=to_damper(link.damper),  # a law the model refuses failed validation
                axle=(link.axle or name) if group == "tyre" else None,
            )
        )
    return Vehicle(
        bodies=tuple(bodies.values()),
        links=tuple(links),
        occupant=_point(config.occupant, bodies),
        static_load=dict(config.static_load),
        gravity=config.gravity,
    )


def to_road(config):
    """Convert a validated :class:`RoadConfig` into a road model."""
    from ridecli import road

    if config.method == "event":
        from ridecli.events import EventRoad

        event = config.event
        base = None if config.base is None else to_road(config.base)
        return EventRoad(event.shape, event.height, event.length, event.start, base)
    if config.method == "file":
        return road.read_profile_csv(config.file)
    gq = config.gq_n0 if config.gq_n0 is not None else road.ISO_8608_CLASSES[config.road_class]
    spectrum = road.RoadSpectrum(gq, config.n0, config.nq, config.waviness)
    if config.method == "ou":
        return road.OrnsteinUhlenbeckRoad(spectrum)
    return road.SpectralRoad(spectrum, config.n_min, config.n_max)


def to_run(config):
    """Convert a validated :class:`RunConfig` into :class:`RunSettings` (km/h -> m/s)."""
    import numpy as np

    from ridecli.responses import RunSettings

    return RunSettings(
        speeds=np.asarray(config.speeds, dtype=float) / 3.6,
        duration=config.duration,
        transient=config.transient,
        time_step=config.time_step,
        seed=config.seed,
        realisations=config.realisations,
        method=config.method,
        damping=config.damping,
    )

"""Discrete road events (a bump, a pothole, a step, a cosine bump), alone or on a random road.

An event is a deterministic profile over distance, placed where the leading (front) contact
meets it after driving ``start`` metres; the contacts behind meet it later, as they meet a
random road (spec section 4). On top of a random ``base`` road the two profiles add.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

from ridecli.road import MeasuredRoad

#: The event shapes, each an elevation over the event's own coordinate ``0 <= x <= length``.
SHAPES = ("bump", "pothole", "step", "cosine")


def event_elevation(shape, height, length, x):
    """Elevation of an event at distance ``x`` from its start [m].

    Parameters
    ----------
    shape : {"bump", "pothole", "step", "cosine"}
        ``bump``: the half sine ``height sin(pi x / length)``; ``cosine``: the smooth
        ``height (1 - cos(2 pi x / length)) / 2``; ``pothole``: a flat-bottomed hole,
        ``-height`` over the length (its edges are as sharp as the profile's spacing);
        ``step``: a ramp of ``height`` over the length, then level at ``height``.
    height : float
        Height of the bump, step or cosine, depth of the pothole [m].
    length : float
        Length of the event along the road [m].
    x : ndarray
        Distances from the event's start [m].

    Returns
    -------
    ndarray
        Elevation, zero before the event (and after it but for a step) [m].
    """
    x = np.asarray(x, dtype=float)
    inside = (x >= 0.0) & (x <= length)
    phase = np.where(inside, x / length, 0.0)
    if shape == "bump":
        return np.where(inside, height * np.sin(np.pi * phase), 0.0)
    if shape == "cosine":
        return np.where(inside, 0.5 * height * (1.0 - np.cos(2.0 * np.pi * phase)), 0.0)
    if shape == "pothole":
        return np.where(inside, -height, 0.0)
    if shape == "step":
        return height * np.clip(x / length, 0.0, 1.0)
    raise ValueError(f"event shape must be one of {', '.join(SHAPES)}, got {shape!r}")


@dataclass(frozen=True)
class EventRoad:
    """A discrete event on a flat road or on a random ``base`` road.

    Parameters
    ----------
    shape : str
        One of :data:`SHAPES` (see :func:`event_elevation`).
    height : float
        [m]
    length : float
        [m]
    start : float
        Distance the leading contact drives before it meets the event [m].
    base : road model or None
        The random (or measured) road the event lies on; None: a flat road.
    lead : float
        Distance of the leading contact ahead of the trailing one, where it starts on the
        profile [m]; set by :meth:`placed` for the vehicle that drives it.
    """

    shape: str
    height: float
    length: float
    start: float
    base: object = None
    lead: float = 0.0

    @property
    def deterministic(self):
        """Whether every realisation is the same road (no base, or a measured one)."""
        return self.base is None or isinstance(self.base, MeasuredRoad)

    def placed(self, vehicle):
        """The same event placed for ``vehicle``: ``lead`` is the distance of its leading
        road contact ahead of its trailing one, which starts at 0 on the profile [m]."""
        from ridecli.vehicle import assemble

        contacts = assemble(vehicle).road_x  # leading contact first
        return replace(self, lead=float(contacts[0] - contacts[-1]))

    def generate(self, length, dx, rng, count=1):
        """``count`` profiles: the base road's (or zeros) plus the event.

        Parameters
        ----------
        length : float
            [m]
        dx : float
            Sample spacing [m].
        rng : numpy.random.Generator
            Draws the base road.
        count : int

        Returns
        -------
        ndarray (count, n_samples)
            Elevations [m] at ``s = 0, dx, 2 dx, ...``.
        """
        samples = int(np.ceil(length / dx)) + 1
        if self.base is None:
            profiles = np.zeros((count, samples))
        else:
            profiles = self.base.generate(length, dx, rng, count)
        distance = np.arange(samples) * dx
        event = event_elevation(self.shape, self.height, self.length,
                                distance - self.lead - self.start)
        return profiles + event[None, :]

    def end(self):
        """Distance the leading contact drives until it leaves the event [m]."""
        return self.start + self.length

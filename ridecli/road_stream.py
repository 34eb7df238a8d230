"""Road profiles handed to the time kernel window by window (issue 13: a long drive in memory
that does not grow with its length).

A :class:`ProfileStream` stands for the profiles :func:`ridecli.responses.road_profiles`
would draw (the same road, length, spacing, seed and realisations) without drawing them: each
pass over it (:meth:`ProfileStream.windows`) draws them from the start, piece by piece
(:meth:`ridecli.road.OrnsteinUhlenbeckRoad.pieces`, the whole draw's bits), and holds only
the samples from the window asked for last onwards, and filters them by the compiled
recursion (:mod:`ridecli.solvers.recursion`: the time method has loaded numba, where
scipy.signal would cost 70 MB and half a second to import, the Python recursion 0.2 s per
million samples). Only the OU road (eq. 3) is drawn in
pieces; the spectral road is one inverse FFT over the whole length and a measured profile is
read whole, so those are handed over whole (:func:`streamable`).
"""

from __future__ import annotations

import numpy as np

from ridecli import road as road_module
from ridecli.road import OrnsteinUhlenbeckRoad

#: Samples a window holds beyond the contacts' first and last positions [samples]: the
#: interpolation's next sample, and rounding of the positions (relative 1e-16 of at most
#: 10^9 samples) with a wide margin.
WINDOW_MARGIN = 4


def streamable(road):
    """Whether ``road`` can be drawn piece by piece (:class:`ProfileStream`): the OU road."""
    return isinstance(road, OrnsteinUhlenbeckRoad)


class ProfileStream:
    """The road profiles of a run, drawn piece by piece as the kernel reaches them.

    Parameters
    ----------
    road : OrnsteinUhlenbeckRoad
    length : float
        Length of the whole profiles [m].
    dx : float
        Sample spacing [m].
    seed : int
        Realisation ``r`` comes from child ``r`` of ``SeedSequence(seed)``, as
        :func:`ridecli.responses.road_profiles` draws it.
    realisations : int
    """

    def __init__(self, road, length, dx, seed, realisations):
        self.road = road
        self.dx = dx
        self.samples = int(np.ceil(length / dx)) + 1  # as the generator counts them
        self.seeds = np.random.SeedSequence(seed).spawn(realisations)

    @property
    def shape(self):
        """(realisations, samples) of the whole profiles."""
        return (len(self.seeds), self.samples)

    @property
    def size(self):
        """Samples of the whole profiles."""
        return self.shape[0] * self.shape[1]

    def windows(self):
        """A new pass over the profiles from their start (:class:`ProfileWindows`)."""
        return ProfileWindows(self)

    def held_samples(self, span):
        """Samples of each profile held at once by a pass whose windows span at most
        ``span`` [m]: the window, the piece being drawn and the margins, at most the whole;
        twice that while a piece is appended (the held samples and their copy), or the held
        samples and the window's copy (several realisations) handed to the kernel."""
        return min(self.samples, int(np.ceil(span / self.dx)) + 2 * WINDOW_MARGIN
                   + 2 * road_module.GENERATION_PIECE)


class ProfileWindows:
    """One pass over a :class:`ProfileStream`: windows of every profile, in order.

    Parameters
    ----------
    stream : ProfileStream
    """

    def __init__(self, stream):
        self.dx = stream.dx
        self.samples = stream.samples
        from ridecli.solvers.recursion import first_order_recursion  # numba's, compiled

        self.pieces = [stream.road.pieces(stream.samples, stream.dx, np.random.default_rng(seed),
                                          first_order_recursion) for seed in stream.seeds]
        self.first = 0  # the whole profiles' sample of held's column 0
        self.held = np.empty((len(self.pieces), 0))

    def covering(self, near, far):
        """The profiles' samples from distance ``near`` to ``far`` [m] and the interpolation's
        margin: (offset, window), the window (realisations, n) [m] holding samples ``offset``
        to ``offset + n - 1`` of the whole profiles. ``near`` never goes back from the
        previous call's; the samples before it are let go."""
        first = max(int(np.floor(near / self.dx)) - WINDOW_MARGIN, 0)
        stop = min(int(np.floor(far / self.dx)) + 2 + WINDOW_MARGIN, self.samples)
        if first < self.first:
            raise ValueError(f"profile window from sample {first}, before the held "
                             f"{self.first}")
        while self.first + self.held.shape[1] < stop:
            self._let_go(first)  # before the copy that appends the next piece
            piece = np.stack([next(pieces) for pieces in self.pieces])
            self.held = np.concatenate((self.held, piece), axis=1)
        self._let_go(first)
        return first, np.ascontiguousarray(self.held[:, :stop - first])

    def _let_go(self, first):
        """Stop holding the samples before ``first`` (as far as they are held)."""
        drop = min(max(first - self.first, 0), self.held.shape[1])
        self.held = self.held[:, drop:]
        self.first += drop


def whole_windows(profiles):
    """Windows of profiles drawn whole (ndarray (R, n) [m]): every one is the whole, at
    offset 0, as :meth:`ProfileWindows.covering` returns them, C-contiguous, writeable
    float64 as the kernel takes them (a copy only where they are not)."""
    return _Whole(np.require(profiles, dtype=np.float64, requirements=("C", "W")))


class _Whole:
    """:class:`ProfileWindows` of profiles held whole."""

    def __init__(self, profiles):
        self.profiles = profiles

    def covering(self, near, far):
        """The whole profiles, at offset 0, whatever the distances [m]."""
        return 0, self.profiles

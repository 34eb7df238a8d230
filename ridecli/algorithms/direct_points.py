"""The points scipy's DIRECT will ask for next, followed from its requests (issue 13).

``scipy.optimize.direct`` calls the function on one design at a time, but it fixes the points
of a rectangle before it samples the first: for a selected rectangle it takes its longest sides
(``DIRGet_I`` in scipy/optimize/_direct/DIRsubrout.c), places ``c +- delta e_i`` on each in
unit coordinates with ``delta = 1/3^(k+1)`` for the rectangle's level ``k``
(``DIRSamplepoints``) and calls the function on them in that order, ``+`` before ``-``
(``DIRSamplef``). Its divisions (``DIRDivide``: the sides are cut in the order of
``w_i = min(f(c + delta e_i), f(c - delta e_i))``, ties in dimension order) set every new
rectangle's side lengths. :class:`DirectPoints` keeps the same side lengths and unit centres,
so that at the first request of a rectangle it gives all the rectangle's designs to the bit;
the evaluator can then evaluate them in one batch (:meth:`~.base.Evaluator.prefetch`).

A wrong prediction would cost only time: the evaluator serves a prefetched value only for a
design equal to the bit. Once a request is not the one predicted the tracker stops
predicting for the rest of the run.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np


class DirectPoints:
    """DIRECT's rectangles, followed from the designs it requests and the values it gets.

    Parameters
    ----------
    lower, upper : ndarray (n_var,)
        The bounds given to ``scipy.optimize.direct``.

    Attributes
    ----------
    predicted : int
        Requests that were predicted by an earlier request of the same rectangle.
    lost : bool
        Whether a request was not the one predicted (the tracker then predicts nothing).
    """

    def __init__(self, lower, upper):
        lower, upper = np.asarray(lower, dtype=float), np.asarray(upper, dtype=float)
        # DIRpreprc's scaling: x = (u + lower/(upper - lower)) * (upper - lower) (DIRinfcn)
        self._scale = upper - lower
        self._shift = lower / self._scale
        self._thirds = [1.0]  # 1/3^k, k = 0, 1, ... as far as needed (see _third)
        self._power = 3.0  # 3^len(self._thirds)
        self._centres = []  # unit coordinates of each rectangle's centre
        self._lengths = []  # each rectangle's side levels (side 1/3^level)
        self._first = {}  # bytes of a rectangle's next first request -> the rectangle
        self._pending = None  # the _Sampling of the rectangle being sampled
        self.predicted = 0
        self.lost = False

    def _third(self, level):
        """``1/3^level`` as DIRECT computes it (``DIRInit``: the power of three by repeated
        multiplication, then its reciprocal)."""
        while len(self._thirds) <= level:
            self._thirds.append(1.0 / self._power)
            self._power = self._power * 3.0
        return self._thirds[level]

    def _design(self, unit):
        return (unit + self._shift) * self._scale

    def _register(self, rectangle):
        """Remember the first design DIRECT would ask for when it divides ``rectangle``."""
        lengths = self._lengths[rectangle]
        level = int(lengths.min())
        unit = self._centres[rectangle].copy()
        unit[int(np.argmin(lengths))] += self._third(level + 1)
        self._first[self._design(unit).tobytes()] = rectangle

    def request(self, design):
        """Note a requested design; the designs of its rectangle (``design`` first) when it
        is a rectangle's first request, else None."""
        if self.lost:
            return None
        design = np.asarray(design, dtype=float)
        if not self._centres:  # the first request
            centre = np.full(design.size, 0.5)  # DIRInit's first point, the cube's centre
            self._centres.append(centre)
            self._lengths.append(np.zeros(design.size, dtype=np.int64))
            self._pending = _Sampling(None, None, [self._design(centre)], [])
        elif self._pending is None:
            rectangle = self._first.pop(design.tobytes(), None)
            if rectangle is None:
                self.lost = True
                return None
            self._pending = self._sampling(rectangle)
        if self._pending.designs[len(self._pending.values)].tobytes() != design.tobytes():
            self.lost = True
            return None
        if len(self._pending.values) > 0:
            self.predicted += 1
            return None
        if self._pending.rectangle is None:
            return None
        return np.array(self._pending.designs)

    def _sampling(self, rectangle):
        """The points DIRECT samples to divide ``rectangle``, in its order."""
        lengths = self._lengths[rectangle]
        level = int(lengths.min())
        dimensions = np.flatnonzero(lengths == level)  # DIRGet_I: the longest sides
        delta = self._third(level + 1)  # DIRSamplepoints' delta, thirds(level + 1)
        centre = self._centres[rectangle]
        units = []
        for dimension in dimensions:  # DIRSamplepoints: c + delta, then c - delta
            for sign in (1.0, -1.0):
                unit = centre.copy()
                unit[dimension] = centre[dimension] + sign * delta
                units.append(unit)
        return _Sampling(rectangle, dimensions, [self._design(unit) for unit in units], [],
                         units)

    def record(self, value):
        """Note the value DIRECT got for the last request; divides the rectangle once all
        its points have one."""
        if self.lost or self._pending is None:
            return
        sampling = self._pending
        sampling.values.append(float(value))
        if len(sampling.values) < len(sampling.designs):
            return
        self._pending = None
        if sampling.rectangle is None:  # the centre: DIRInit then divides the whole cube
            self._register(0)
            return
        self._divide(sampling)
        for rectangle in [sampling.rectangle, *range(len(self._centres) - len(sampling.units),
                                                     len(self._centres))]:
            self._register(rectangle)

    def _divide(self, sampling):
        """DIRDivide's side lengths: the new rectangles, and the divided one's sides."""
        parent = self._lengths[sampling.rectangle]
        level = int(parent.min())
        children = [parent.copy() for _ in sampling.units]  # DIRSamplepoints copies them
        smallest, order = {}, []
        for index, dimension in enumerate(sampling.dimensions):
            plus, minus = sampling.values[2 * index], sampling.values[2 * index + 1]
            smallest[dimension] = minus if minus < plus else plus  # C's MIN(minus, plus)
            _insert(order, dimension, index, smallest)
        for rank, (dimension, _) in enumerate(order):
            parent[dimension] = level + 1
            for _, index in order[rank:]:
                children[2 * index][dimension] = level + 1
                children[2 * index + 1][dimension] = level + 1
        self._centres.extend(sampling.units)
        self._lengths.extend(children)


def _insert(order, dimension, index, smallest):
    """DIRInsertList_2: put ``(dimension, index)`` into ``order``, sorted by ``smallest``,
    after its equals (its comparisons kept as written, for NaN)."""
    entry = (dimension, index)
    if not order or smallest[order[0][0]] > smallest[dimension]:
        order.insert(0, entry)
        return
    for position in range(1, len(order)):
        if smallest[dimension] < smallest[order[position][0]]:
            order.insert(position, entry)
            return
    order.append(entry)


@dataclass
class _Sampling:
    """A rectangle being sampled: its index (None: DIRECT's first point, the centre), the
    dimensions it is cut along, its designs in request order, their values so far and its
    points in unit coordinates."""

    rectangle: int | None
    dimensions: np.ndarray | None
    designs: list
    values: list
    units: list = field(default_factory=list)

"""The OU road's first-order recursion compiled (numba), for profiles drawn piece by piece
while the time method runs (:mod:`ridecli.road_stream`): the time method has numba loaded
already, where scipy.signal's lfilter would cost its import (about 70 MB of resident memory
and half a second) and the Python recursion 0.2 s per million samples.

Imported by :mod:`ridecli.road_stream` when a streamed profile is drawn, and by
:func:`ridecli.road_realisations.time_profiles` for the time method's whole profiles.
"""

from __future__ import annotations

import numba
import numpy as np


@numba.njit
def first_order_recursion(x, rho):
    """``y_0 = x_0``, ``y_k = x_k + rho y_(k-1)`` of a 1-D array, bit for bit as
    :func:`ridecli.road.first_order_recursion` (the same operations in the same order; no
    fused multiply-add, numba's default).

    Parameters
    ----------
    x : ndarray (n,)
        Innovations, any unit [u].
    rho : float
        Recursion coefficient [-].

    Returns
    -------
    ndarray (n,)
        The filtered sequence [u].
    """
    y = np.empty_like(x)
    previous = 0.0
    for k in range(x.size):
        if k == 0:
            previous = x[0]
        else:
            previous = x[k] + rho * previous
        y[k] = previous
    return y


try:  # on disk, as the kernel's (ridecli.solvers.kernel); numba.njit(cache=True) would raise
    first_order_recursion.enable_caching()
except RuntimeError:  # numba found no writable cache directory, not even the user's: compiled
    pass  # in each process that draws a profile (0.2 s of CPU)

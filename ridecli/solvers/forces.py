"""The damper laws' forces in the compiled kernel, per lane (numba).

Imported only by :mod:`ridecli.solvers.kernel`: eq. (5) with its bleed band in arithmetic
that vectorises across the lanes (its power by :mod:`ridecli.solvers.power`, with the error
bound stated there), the tabulated law (``dampers.TableDamper``) one lane at a time, and
eq. (5)'s parameters gathered for a group's lanes.
"""

from __future__ import annotations

import numba
import numpy as np

from ridecli.dampers import KERNEL_POWER
from ridecli.solvers.power import power

#: Smallest positive normal double: the argument of :func:`power` is kept at or above it.
_TINY = 2.2250738585072014e-308


@numba.njit(forceinline=True, error_model="numpy")
def power_force(rate, gain_extension, gain_compression, exponent, bleed, inverse_bleed):
    """Eq. (5) with its bleed band (``dampers.PowerLawDamper``) at relative velocity
    ``rate`` [m/s]; [N]. ``gain_*`` are ``c1 (1 +- c2)``; below the bleed velocity
    ``bleed^c3 * speed / bleed = bleed^(c3 - 1) speed``, the linear part."""
    speed = abs(rate)
    low = bleed if bleed > _TINY else _TINY  # selects, not max(): vectorisable
    profile = power(speed if speed > low else low, exponent)
    profile = profile * (speed * inverse_bleed) if speed < bleed else profile
    gain = gain_extension if rate > 0.0 else gain_compression
    return gain * profile if speed > 0.0 else 0.0


@numba.njit(inline="always")
def table_force(parameters, b, j, count, v):
    """Force of the tabulated law ``j`` of system ``b`` at relative velocity v [m/s]
    (``dampers.TableDamper``): [N].

    ``parameters[b, j, :count]`` velocities, ``parameters[b, j, count:2 count]`` forces;
    evaluated from the segment end nearer to v = 0 so that F v >= 0 holds in floating point.
    """
    k = 0
    while k < count - 2 and v > parameters[b, j, k + 1]:
        k += 1
    rise = parameters[b, j, count + k + 1] - parameters[b, j, count + k]
    slope = rise / (parameters[b, j, k + 1] - parameters[b, j, k])
    anchor = k if parameters[b, j, k] >= 0.0 else k + 1
    return parameters[b, j, count + anchor] + slope * (v - parameters[b, j, anchor])



@numba.njit
def power_parameters(nl_code, nl_par, system):
    """Per damper and lane: whether every lane has eq. (5) (``uniform``, (m,)), and its
    ``c1 (1 + c2)``, ``c1 (1 - c2)``, ``c3``, bleed velocity and its inverse, (m, lanes)."""
    m = nl_code.shape[1]
    width = system.size
    uniform = np.ones(m, dtype=np.bool_)
    gain_extension = np.zeros((m, width))
    gain_compression = np.zeros((m, width))
    exponent = np.ones((m, width))
    bleed = np.zeros((m, width))
    inverse_bleed = np.zeros((m, width))
    for j in range(m):
        for lane in range(width):
            b = system[lane]
            if nl_code[b, j] != KERNEL_POWER:
                uniform[j] = False
                continue
            c1, c2, velocity = nl_par[b, j, 0], nl_par[b, j, 1], nl_par[b, j, 3]
            gain_extension[j, lane] = c1 * (1.0 + c2)
            gain_compression[j, lane] = c1 * (1.0 - c2)
            exponent[j, lane] = nl_par[b, j, 2]
            bleed[j, lane] = velocity
            inverse_bleed[j, lane] = 1.0 / velocity if velocity > 0.0 else 0.0
    return uniform, gain_extension, gain_compression, exponent, bleed, inverse_bleed

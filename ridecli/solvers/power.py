"""``x ** y`` for the compiled kernel, in arithmetic the compiler can vectorise (numba).

The damper law's ``|v| ** c3`` took a quarter of the kernel's time as a call to the C
library's ``pow``, one lane at a time (no vector ``pow`` without Intel's SVML). Here it is
``exp(y log x)`` written out: the logarithm by fdlibm's reduction and polynomial
(``e_log.c``: ``x = 2^k m``, ``m`` in ``[sqrt(1/2), sqrt(2))``, ``log m = 2 atanh(s)``,
``s = (m - 1) / (m + 1)``), the exponential by ``exp(t) = 2^j exp(r)``, ``|r| <= ln(2) / 2``,
with exp(r) as its Taylor polynomial of degree 13 (remainder below 6e-18 relative; by
Estrin's scheme, whose short dependency chains let the lanes' vectors overlap), and
``2^k``, ``m`` and ``2^j`` read and written as the bits of the float. Only additions,
multiplications, one division, rounding and integer operations: every lane of a vector gives
the bits the scalar code gives.

Error bound: relative error at most ``(1.5 |y ln x| + 4) * 2^-52`` against the exact
``x ** y`` for ``x`` a positive normal float and ``|y ln x| <= 708``. An absolute error d of
``t = y ln x`` is a relative error d of ``exp(t)``: the logarithm's error, below one unit in
the last place of ``ln x``, multiplied by ``y``, gives ``|t| 2^-52``, and the rounding of the
product half a unit of ``t``, ``|t| 2^-53``; the exponential's reduction and polynomial add
at most 4 units of ``2^-52``. (The first statement, ``(|y ln x| + 4) 2^-52``, left out the
product's rounding: a review found 1.07 times it at ``|t| = 546``.) Outside, ``t = y ln x``
is clamped to ``+-708``. Tested in tests/validation/test_kernel_power.py against numpy's
``**`` (correctly rounded within 1 ulp) over the velocities and exponents of the dampers.
"""

from __future__ import annotations

import math

import numba
from llvmlite import ir
from numba import types
from numba.extending import intrinsic

#: fdlibm's coefficients of ``(log m - 2 s) / s`` as a polynomial in ``s^2`` (``e_log.c``).
_LG = (6.666666666666735130e-01, 3.999999999940941908e-01, 2.857142874366239149e-01,
       2.222219843214978396e-01, 1.818357216161805012e-01, 1.531383769920937332e-01,
       1.479819860511658591e-01)
#: ln 2 split so that ``k * _LN2_HIGH`` is exact for ``|k| < 2^20`` (fdlibm's ln2_hi, ln2_lo).
_LN2_HIGH = 6.93147180369123816490e-01
_LN2_LOW = 1.90821492927058770002e-10
_INVERSE_LN2 = 1.44269504088896338700e00
_SQRT2 = 1.41421356237309514547e00
#: Beyond this ``|y ln x|`` the result over- or underflows a double.
_EXPONENT_LIMIT = 708.0
#: 1 / n! for n = 2..13: the Taylor coefficients of exp(r).
_TAYLOR = tuple(1.0 / math.factorial(n) for n in range(2, 14))

_MANTISSA = 0x000FFFFFFFFFFFFF
_ONE_EXPONENT = 0x3FF0000000000000


@intrinsic
def _bits(typing_context, value):
    """The bits of a float64 as an int64 (no conversion)."""
    def codegen(context, builder, signature, arguments):
        return builder.bitcast(arguments[0], ir.IntType(64))

    return types.int64(types.float64), codegen


@intrinsic
def _float(typing_context, value):
    """The float64 whose bits are an int64 (no conversion)."""
    def codegen(context, builder, signature, arguments):
        return builder.bitcast(arguments[0], ir.DoubleType())

    return types.float64(types.int64), codegen


@numba.njit(forceinline=True, error_model="numpy")
def logarithm(x):
    """Natural logarithm of a positive normal float (fdlibm ``e_log.c``, below 1 ulp)."""
    bits = _bits(x)
    exponent = (bits >> 52) - 1023
    mantissa = _float((bits & _MANTISSA) | _ONE_EXPONENT)  # in [1, 2)
    high = mantissa > _SQRT2
    mantissa = 0.5 * mantissa if high else mantissa
    k = float(exponent + 1 if high else exponent)
    f = mantissa - 1.0
    s = f / (2.0 + f)
    z = s * s
    w = z * z
    odd = w * (_LG[1] + w * (_LG[3] + w * _LG[5]))
    even = z * (_LG[0] + w * (_LG[2] + w * (_LG[4] + w * _LG[6])))
    tail = odd + even
    half_square = 0.5 * f * f
    return k * _LN2_HIGH - ((half_square - (s * (half_square + tail) + k * _LN2_LOW)) - f)


@numba.njit(forceinline=True, error_model="numpy")
def exponential(t):
    """``e ** t`` for ``|t| <= 708`` (clamped there): ``2^j`` times Taylor's exp(r)."""
    t = min(max(t, -_EXPONENT_LIMIT), _EXPONENT_LIMIT)
    j = math.floor(t * _INVERSE_LN2 + 0.5)
    r = (t - j * _LN2_HIGH) - j * _LN2_LOW
    c = _TAYLOR  # 1/2!, 1/3!, ...: Estrin's scheme, a chain of 8 operations instead of 26
    r2 = r * r
    r4 = r2 * r2
    low = ((1.0 + r) + r2 * (c[0] + r * c[1])) + r4 * ((c[2] + r * c[3]) + r2 * (c[4] + r * c[5]))
    high = ((c[6] + r * c[7]) + r2 * (c[8] + r * c[9])) + r4 * (c[10] + r * c[11])
    series = low + (r4 * r4) * high
    return series * _float((int(j) + 1023) << 52)


@numba.njit(forceinline=True, error_model="numpy")
def power(x, y):
    """``x ** y`` for a positive normal ``x``, relative error below ``(1.5 |y ln x| + 4) 2^-52``."""
    return exponential(y * logarithm(x))

"""Many small linear systems solved at once, stored unknown-first (the statistical
linearisation's Woodbury systems, one a system and frequency: ``ridecli.solvers.low_rank``)."""

from __future__ import annotations

import numpy as np


def solve_components(matrix, rhs):
    """Solve stacked small systems stored unknown-first.

    One or two unknowns (the paper's vehicles: a damper per axle) in closed form (Cramer's
    rule, elementwise over the stack: no per-system call), more by ``np.linalg.solve``.

    Parameters
    ----------
    matrix : ndarray (m, m, ...)
    rhs : ndarray (m, ...)

    Returns
    -------
    ndarray (m, ...)
    """
    size = rhs.shape[0]
    if size == 1:
        return rhs / matrix[0]
    if size == 2:  # (each product into a kept array: fresh temporaries cost as much)
        determinant = matrix[0, 0] * matrix[1, 1]
        other = matrix[0, 1] * matrix[1, 0]
        np.subtract(determinant, other, out=determinant)
        found = np.empty(rhs.shape, dtype=np.result_type(matrix, rhs))
        np.multiply(rhs[0], matrix[1, 1], out=found[0])
        np.subtract(found[0], np.multiply(matrix[0, 1], rhs[1], out=other), out=found[0])
        np.multiply(matrix[0, 0], rhs[1], out=found[1])
        np.subtract(found[1], np.multiply(matrix[1, 0], rhs[0], out=other), out=found[1])
        # one complex division a system and frequency, not two
        found *= np.divide(1.0, determinant, out=determinant)
        return found
    stacked = np.moveaxis(matrix, (0, 1), (-2, -1))
    return np.moveaxis(np.linalg.solve(stacked, np.moveaxis(rhs, 0, -1)[..., None])[..., 0],
                       -1, 0)

"""Frequency responses of a batch whose nonlinear links' damping changes from iteration to
iteration (statistical linearisation): the start model solved once by its modes, each change
of the coefficients applied as a low-rank update.

With the nonlinear links' coefficients at the start, ``c_0``, the dynamic matrix is
``D_0(w) = K - w^2 M + i w C_0`` (``frequency``'s module docstring). A change ``dc`` of the
coefficients of the m nonlinear links, whose deflections are ``U^T z`` (``U = G_nl^T``,
n x m), gives ``D = D_0 + U W U^T`` and the road forcing ``r = r_0 + U W b`` with
``W = i w diag(dc)`` and ``b = E_nl e(w)`` (the links' road inputs). Then
(Sherman-Morrison-Woodbury, in the form without ``W^-1``) the links' coordinate deflections
``X = U^T z`` solve the m x m system

    (I + S W) X = a + S W b,   S = U^T D_0^-1 U,  a = U^T D_0^-1 r_0,

and the coordinates are ``z = z_0 - Y W (X - b)`` with ``z_0 = D_0^-1 r_0``, ``Y = D_0^-1 U``.
``D_0^-1`` comes from the modes of the start model's state matrix
``A = [[0, I], [-M^-1 K, -M^-1 C_0]] = V diag(lambda) V^-1``:
``D_0(w)^-1 = V_z diag(1 / (i w - lambda)) V^-1_v M^-1`` (``V_z`` the coordinate rows of V,
``V^-1_v`` the velocity columns of its inverse), a sum over 2n poles per frequency instead of
an n x n solve per frequency and iteration (``frequency.solve``, which :class:`DirectSolver`
keeps for the systems the pole sum does not suit).

The start model is damped (``ridecli.stability.check_damped``), so ``D_0`` is well
conditioned at every real frequency; a system whose modes are (nearly) defective, which the
pole sum would resolve poorly, is solved directly (:func:`solver`). On the shipped vehicles
the two agree to 1e-13 relative (``tests/validation/test_low_rank.py``).
"""

from __future__ import annotations

import numpy as np

from ridecli import budget
from ridecli.road import temporal_psd
from ridecli.solvers import frequency
from ridecli.solvers.small_solves import solve_components
from ridecli.stability import state_matrices

#: Largest condition number (Frobenius) of a system's eigenvector matrix for the pole sum; the
#: sum's relative rounding error grows with it, about ``1e-16`` times it (a system above is
#: solved directly by ``frequency.solve``). The shipped vehicles' are 88 (quarter car), 393
#: (truck) and 482 (tandem) at the statlin start, their pole sums within 1e-13 of the direct
#: solve.
MAX_CONDITION = 1e6


def modes(batch, damping):
    """Poles and the two halves of the modal expansion of ``D(w)^-1``.

    Parameters
    ----------
    batch : SystemBatch
    damping : ndarray (B, L)
        Link damping [N s/m].

    Returns
    -------
    poles : ndarray (B, 2n)
        Eigenvalues of the state matrix [1/s].
    right : ndarray (B, n, 2n)
        Coordinate rows of the eigenvectors, ``V_z``.
    left : ndarray (B, 2n, n)
        ``V^-1_v M^-1`` [1/kg].
    condition : ndarray (B,)
        Frobenius condition number of each system's eigenvector matrix [-].
    """
    n = batch.mass.shape[1]
    poles, vectors = np.linalg.eig(state_matrices(batch.mass, batch.stiffness_matrix(),
                                                  batch.damping_matrix(damping)))
    inverse = inverse_or_nan(vectors)
    condition = (np.linalg.norm(vectors, axis=(1, 2)) * np.linalg.norm(inverse, axis=(1, 2)))
    condition = np.where(np.isfinite(condition), condition, np.inf)
    return poles, vectors[:, :n, :], inverse[:, :, n:] / batch.mass[:, None, :], condition


def inverse_or_nan(matrices):
    """Inverse of each matrix of a stack, NaN for a singular one (a defective system's
    eigenvectors: its condition is then infinite and the direct solve takes it)."""
    with np.errstate(all="ignore"):
        try:
            return np.linalg.inv(matrices)
        except np.linalg.LinAlgError:
            found = np.full(matrices.shape, np.nan, dtype=matrices.dtype)
            for index, matrix in enumerate(matrices):
                try:
                    found[index] = np.linalg.inv(matrix)
                except np.linalg.LinAlgError:
                    pass  # stays NaN
            return found


def well_conditioned(condition):
    """Which systems the pole sum may solve (eigenvector condition below MAX_CONDITION)."""
    return condition < MAX_CONDITION


def _pole_sums(resolvent, first, second, out):
    """``sum_k first[i, k] resolvent[k, f] second[k, j]`` per system, written to ``out``
    (I, J, B, nf), each component contiguous over the systems and frequencies.

    One matrix product of the resolvent per system (never mixing systems, so that a system's
    values do not depend on its batch).
    """
    size, poles = resolvent.shape[:2]
    rows, columns = first.shape[1], second.shape[2]
    # a C-ordered operand: numpy's matmul leaves BLAS for its own loops (much slower) on others
    outer = np.ascontiguousarray(second[:, :, :, None] * first.transpose(0, 2, 1)[:, :, None, :])
    # the product transposed, (B, J I, nf): frequencies innermost, since numpy's elementwise
    # loops over axes of 2 (a (B, nf, J, I) layout) cost several times the arithmetic
    product = (outer.reshape(size, poles, -1).transpose(0, 2, 1)
               @ resolvent).reshape(size, columns, rows, -1)
    out[...] = product.transpose(2, 1, 0, 3)


#: Bytes of a (systems, 2n, nf) complex array processed at once: the chains of products and
#: elementwise steps over the resolvent run a few systems at a time, so that each step finds
#: the last one's arrays in the core's cache (a whole batch's are megabytes). Every step is a
#: system's own (one matrix product per system), so the bits do not depend on the chunks.
CHUNK_BYTES = 2**18


def system_chunks(size, poles, frequencies):
    """Slices of at most :data:`CHUNK_BYTES` worth of (2n, nf) complex arrays covering
    ``size`` systems (at least one system each)."""
    step = max(1, CHUNK_BYTES // (16 * poles * frequencies))
    return [slice(start, min(start + step, size)) for start in range(0, size, step)]


class LowRankSolver:
    """The start model of a batch solved on the quadrature nodes, ready for updates.

    Parameters
    ----------
    batch : SystemBatch
        Assembled with ``damping="nonlinear"``; every system well conditioned
        (:func:`well_conditioned`).
    road : road model with ``psd(n)``
    damping : ndarray (B, L)
        Link damping of the start model [N s/m].
    nodes : (ndarray, ndarray)
        Quadrature nodes [Hz] and weights.
    f_high : float
        Last panel edge of the quadrature, where its tail starts [Hz].
    start_modes : tuple, optional
        :func:`modes` of ``(batch, damping)`` when already computed.
    """

    def __init__(self, batch, road, damping, nodes, f_high, start_modes=None):
        self.batch, self.f_high = batch, f_high
        links = list(batch.nonlinear)
        self.start = damping[:, links]
        self.frequency, self.weights = nodes
        size, n = batch.mass.shape
        m, r = len(links), batch.delays.shape[1]
        # the largest arrays: the (B, 2n, nf) resolvent and the solution's modal amplitudes,
        # the (B, nf, n, 2r + m) products of the solution, its (B, nf, n + L + r) responses and the
        # (m, m, B, nf) update, 16 bytes each entry, doubled for temporaries
        budget.check_memory(
            "the frequency solution",
            32.0 * size * self.frequency.size * (n * (5 + 2 * r + m) + batch.geometry.shape[1]
                                                 + r + m * m),
            f"{size} systems x {self.frequency.size} frequencies x {n} coordinates",
            "use fewer speeds or designs per run")
        poles, right, left, _ = start_modes if start_modes is not None else modes(batch, damping)
        road_stiffness, road_damping = batch.road_matrices(damping)
        # e(w), (B, nf, r), and the road inputs' displacements and rates, (B, 2r, nf): the
        # same for every design of an optimisation (remembered; read-only)
        self.omega, self.phase, self.inputs, self.rows = frequency.remembered(
            ("road inputs", batch.delays.shape, batch.delays.tobytes(),
             self.frequency.tobytes()), lambda: _road_inputs(self.frequency, batch.delays))
        # what the road inputs and the links force in the modes, V^-1_v M^-1 [K_r, C_r, U],
        # (B, 2n, 2r + m), and the road inputs they multiply; without damping at the contacts
        # (the truck's and quarter car's tyres), V^-1_v M^-1 [K_r, U] and e alone: the rates' terms
        # are exact zeros, which change no sum
        links_geometry = batch.geometry[:, links, :]  # U^T, (B, m, n)
        link_columns = links_geometry.transpose(0, 2, 1)
        if road_damping.any():
            self.modal_forcing = left @ np.concatenate((road_stiffness, road_damping,
                                                        link_columns), axis=-1)
            self.road_terms = self.inputs
        else:
            self.modal_forcing = left @ np.concatenate((road_stiffness, link_columns), axis=-1)
            self.road_terms = self.rows
        self.right = right
        link_modes = links_geometry @ right  # U^T V_z, (B, m, 2n)
        self.rate = 1j * self.omega  # i w, (nf,)
        poles_count, frequencies = right.shape[2], self.frequency.size
        inputs_count = self.modal_forcing.shape[2] - m
        # 1 / (i w - lambda_k): the start model's poles at each frequency, (B, 2n, nf),
        # frequencies innermost (as every array here: numpy's loops over short axes cost
        # several times the arithmetic); it is the one array of that size: every response is
        # one matrix product of it (never einsum: 10-20 times slower on complex arrays)
        self.resolvent = np.empty((size, poles_count, frequencies), dtype=complex)
        # U^T D_0^-1 [K_r, C_r, U] per frequency, stored unknown-first, (m, 2r + m, B, nf):
        # each component contiguous over the systems and frequencies; its last m columns are
        # S = U^T D_0^-1 U
        sums = np.empty((m, inputs_count + m, size, frequencies), dtype=complex)
        for chunk in system_chunks(size, poles_count, frequencies):
            resolvent = np.subtract(self.rate[None, None, :], poles[chunk, :, None],
                                    out=self.resolvent[chunk])
            np.divide(1.0, resolvent, out=resolvent)
            _pole_sums(resolvent, link_modes[chunk], self.modal_forcing[chunk],
                       sums[:, :, chunk])
        # i w S, (m, m, B, nf): what each iteration scales by the coefficients' change
        self.rated_compliance = sums[:, inputs_count:] * self.rate
        # a = U^T z_0 = U^T D_0^-1 r_0 (m, B, nf): the road inputs' columns applied to them
        terms = self.road_terms.transpose(1, 0, 2)  # (2r, B, nf)
        self.start_deflection = sums[:, 0] * terms[0]
        for column in range(1, inputs_count):
            self.start_deflection += sums[:, column] * terms[column]
        # b, None when no nonlinear link meets the road (the suspensions: b = 0)
        self.link_road = (_components(self.phase @ batch.road_selection[:, links, :]
                                      .transpose(0, 2, 1))
                          if batch.road_selection[:, links, :].any() else None)
        # G_t and |i w|^2 G_t, (B, nf) each (remembered with the road, which keeps its id)
        _, self.road_psd, self.velocity_psd = frequency.remembered(
            ("road psd", id(road), batch.speed.tobytes(), self.frequency.tobytes()),
            lambda: _road_spectra(road, self.frequency, batch.speed))
        self.last = (None, None)  # the last coefficients and their link_deflection

    def link_deflection(self, coefficients):
        """The nonlinear links' deflections ``X - b`` (m, B, nf) and the coefficients' change
        from the start, ``dc`` (m, B) [N s/m] (``W = i w diag(dc)``).

        Parameters
        ----------
        coefficients : ndarray (B, m)
            The nonlinear links' damping [N s/m].
        """
        last_coefficients, found = self.last
        if (last_coefficients is not None and last_coefficients.shape == coefficients.shape
                and (last_coefficients == coefficients).all()):
            return found  # the solution at the iteration's last coefficients (np.array_equal)
        change = (coefficients - self.start).T  # dc, (m, B)
        # S W = (i w S) diag(dc): real factors applied to the (real, imaginary) pairs
        scaled = np.empty_like(self.rated_compliance)
        np.multiply(self.rated_compliance.view(float), change[None, :, :, None],
                    out=scaled.view(float))
        rhs = self.start_deflection
        if self.link_road is not None:
            rhs = rhs.copy()
            for link in range(change.shape[0]):
                rhs += scaled[:, link] * self.link_road[link]
        for j in range(change.shape[0]):
            scaled[j, j] += 1.0
        deflection = solve_components(scaled, rhs)
        if self.link_road is not None:
            deflection -= self.link_road
        self.last = (coefficients.copy(), (deflection, change))
        return deflection, change

    def velocity_std(self, coefficients):
        """RMS relative velocity of every nonlinear link, (B, m) [m/s]."""
        deflection = self.link_deflection(coefficients)[0]
        # (m, B, nf) contiguous: each row summed alike whatever the batch
        density = frequency.power_density(deflection, self.velocity_psd)
        return np.sqrt(frequency.integrate_spectrum(density, self.frequency, self.weights,
                                                    self.f_high)).T

    def solution(self, coefficients):
        """The full :class:`frequency.LinearSolution` with the links at ``coefficients``.

        ``z = V_z diag(1 / (i w - lambda)) V^-1_v M^-1 (r_0 - U W (X - b))``: one product of
        the modes' forcing by the road inputs and the links' correction together.
        """
        deflection, change = self.link_deflection(coefficients)
        negated = -self.rate * change[:, :, None]  # -W, (m, B, nf)
        size, poles_count, frequencies = self.resolvent.shape
        inputs_count = self.road_terms.shape[1]
        # [r_0; -W (X - b)], (B, 2r + m, nf): what V^-1_v M^-1 [K_r, C_r, U] multiplies
        forcing_terms = np.empty((size, inputs_count + negated.shape[0], frequencies),
                                 dtype=complex)
        forcing_terms[:, :inputs_count] = self.road_terms
        np.multiply(negated, deflection, out=forcing_terms[:, inputs_count:].transpose(1, 0, 2))
        coordinates = np.empty((size, self.right.shape[1], frequencies), dtype=complex)
        for chunk in system_chunks(size, poles_count, frequencies):
            # modal amplitudes, then coordinates: products of at most 2n columns (OpenBLAS
            # threads wider ones, which a loaded host pays for many times over), the
            # elementwise step in place
            modal = self.modal_forcing[chunk] @ forcing_terms[chunk]
            np.multiply(self.resolvent[chunk], modal, out=modal)
            np.matmul(self.right[chunk], modal, out=coordinates[chunk])
        return frequency.linear_solution_of_rows(self.batch, self.frequency, self.weights,
                                                 coordinates, self.rows, self.road_psd.copy(),
                                                 self.f_high)


def _road_inputs(nodes, delays):
    """``w`` (nf,) [1/s], ``e(w)`` (B, nf, r), the road inputs ``[e, i w e]`` (B, 2r, nf) and
    ``e`` as contiguous rows (B, r, nf) at the quadrature nodes [Hz] for contacts ``delays``
    (B, r) [s] behind the leading one."""
    omega = 2 * np.pi * nodes
    phase = frequency.delay_phase(omega, delays)
    rates = phase.transpose(0, 2, 1)  # (B, r, nf)
    return (omega, phase, np.concatenate((rates, 1j * omega[None, None, :] * rates), axis=1),
            np.ascontiguousarray(rates))


def _road_spectra(road, nodes, speed):
    """The road, its temporal PSD ``G_t`` under the leading contact (B, nf) [m^2/Hz] at nodes
    [Hz] for speeds (B,) [m/s], and the road velocity's ``|i w|^2 G_t`` [m^2/s^2/Hz]."""
    psd = temporal_psd(road, nodes[None, :], speed[:, None])
    return road, psd, (2 * np.pi * nodes) ** 2 * psd


def _components(values):
    """(B, nf, m) -> contiguous (m, B, nf)."""
    return np.ascontiguousarray(values.transpose(2, 0, 1))


class DirectSolver:
    """``frequency.solve`` at every coefficient (the systems the pole sum does not suit).

    Parameters as :class:`LowRankSolver`'s.
    """

    def __init__(self, batch, road, damping, nodes, f_high):
        self.batch, self.road, self.damping, self.nodes = batch, road, damping, nodes
        self.grid = frequency.FrequencyGrid(f_high=f_high)
        self.last = (None, None)

    def solution(self, coefficients):
        """:class:`frequency.LinearSolution` with the nonlinear links at ``coefficients``."""
        if self.last[0] is not None and np.array_equal(self.last[0], coefficients):
            return self.last[1]
        damping = self.damping.copy()
        damping[:, list(self.batch.nonlinear)] = coefficients
        found = frequency.solve(self.batch, self.road, damping, self.grid, nodes=self.nodes)
        self.last = (coefficients.copy(), found)
        return found

    def velocity_std(self, coefficients):
        """RMS relative velocity of every nonlinear link, (B, m) [m/s]."""
        return frequency.damper_velocity_std(self.solution(coefficients), self.batch.nonlinear)


class SplitSolver:
    """Systems of one batch shared between solvers: ``parts`` lists (indices, solver)."""

    def __init__(self, size, parts):
        self.size, self.parts = size, parts

    def velocity_std(self, coefficients):
        """RMS relative velocity of every nonlinear link, (B, m) [m/s]."""
        found = np.empty(coefficients.shape)
        for indices, part in self.parts:
            found[indices] = part.velocity_std(coefficients[indices])
        return found

    def solution(self, coefficients):
        """The parts' :class:`frequency.LinearSolution` in batch order."""
        pieces = [(indices, part.solution(coefficients[indices]))
                  for indices, part in self.parts]
        first = pieces[0][1]
        merged = {}
        for name in ("road_psd", "coordinates", "deflection", "occupant_acceleration"):
            shape = getattr(first, name).shape[1:]
            merged[name] = np.empty((self.size, *shape), dtype=getattr(first, name).dtype)
            for indices, piece in pieces:
                merged[name][indices] = getattr(piece, name)
        return frequency.LinearSolution(first.frequency, first.weights, f_high=first.f_high,
                                        **merged)


def solver(batch, road, damping, nodes, f_high, start_modes=None):
    """The solver of a batch's statistical linearisation: the low-rank update for the
    systems whose modes are well conditioned, the direct solve for the others.

    Parameters as :class:`LowRankSolver`'s; returns an object with ``velocity_std(c)`` and
    ``solution(c)`` for the nonlinear links' coefficients ``c`` (B, m) [N s/m].
    """
    start_modes = modes(batch, damping) if start_modes is None else start_modes
    good = well_conditioned(start_modes[3])
    if good.all():
        return LowRankSolver(batch, road, damping, nodes, f_high, start_modes)
    if not good.any():
        return DirectSolver(batch, road, damping, nodes, f_high)
    parts = []
    for chosen, kind in ((good, LowRankSolver), (~good, DirectSolver)):
        indices = np.flatnonzero(chosen)
        part = batch.subset(indices)
        extra = (tuple(value[indices] for value in start_modes),) if chosen is good else ()
        parts.append((indices, kind(part, road, damping[indices], nodes, f_high, *extra)))
    return SplitSolver(batch.size, parts)

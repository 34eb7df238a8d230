"""Exact stationary response of the linear model from its transfer functions and the road PSD.

For a road elevation ``q0(t)`` under the leading contact, contact ``i`` sees ``q0(t - tau_i)``.
With ``D(w) = K - w^2 M + i w C`` the coordinates respond as
``Z(w) = D(w)^-1 (K_r + i w C_r) e(w)``, ``e_i = exp(-i w tau_i)``, and a response with
transfer function ``H(f)`` has variance ``integral_0^inf |H(f)|^2 G_t(f) df`` with
``G_t(f) = Gq(f/u)/u`` (spec sections 4-5).

The integral is evaluated by Gauss-Legendre quadrature on panels whose edges follow the
response: log-spaced panels, edges at the weighting's corners, at every lightly damped mode
``f_n (1 +- k zeta)``, and panels no wider than a fraction of ``1/tau`` where the front and rear
inputs interfere. Beyond the last panel the integrand's power-law tail is added in closed form.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ridecli import budget
from ridecli.allocator import keep_freed_memory
from ridecli.comfort import PAPER_WEIGHTING_EDGES, WK_EDGES, paper_weighting, wk_weighting
from ridecli.errors import SimulationError
from ridecli.road import temporal_psd


@dataclass(frozen=True)
class FrequencyGrid:
    """Settings of the frequency quadrature.

    Parameters
    ----------
    f_low, f_high : float
        First log-spaced edge and last edge [Hz]; ``[0, f_low]`` is one panel.
    panels_per_decade : int
    nodes : int
        Gauss-Legendre nodes per panel.
    interference_fraction : float
        Panel width limit as a fraction of ``1/tau_max`` below ``interference_limit`` [-].
    interference_limit : float
        [Hz]
    """

    f_low: float = 0.02
    f_high: float = 2000.0
    panels_per_decade: int = 4
    nodes: int = 4
    interference_fraction: float = 1.0
    interference_limit: float = 40.0


#: Most panel edges placed for the front-rear interference: a very slow speed has a long delay
#: (the truck reaches it below 0.0007 km/h; its solve would need 20 GB).
MAX_INTERFERENCE_EDGES = 1e6

#: A grid for validation against exact covariances (about 1e-9 relative).
FINE_GRID = FrequencyGrid(f_low=1e-3, f_high=2e4, panels_per_decade=60, nodes=10,
                          interference_fraction=0.1, interference_limit=200.0)


def modal_edges(mass, stiffness, damping):
    """Panel edges around the damped modes of one system [Hz].

    Parameters
    ----------
    mass : ndarray (n,)
    stiffness, damping : ndarray (n, n)
    """
    n = mass.size
    state = np.zeros((2 * n, 2 * n))
    state[:n, n:] = np.eye(n)
    state[n:, :n] = -stiffness / mass[:, None]
    state[n:, n:] = -damping / mass[:, None]
    eigenvalues = np.linalg.eigvals(state)
    eigenvalues = eigenvalues[eigenvalues.imag > 0]
    natural = np.abs(eigenvalues) / (2 * np.pi)
    zeta = -eigenvalues.real / np.abs(eigenvalues)
    edges = [natural * (1 + k * zeta) for k in (-2.0, -1.0, -0.5, 0.0, 0.5, 1.0, 2.0)]
    edges = np.concatenate(edges)
    return edges[edges > 0]


def quadrature(grid, extra_edges=(), max_delay=0.0):
    """Nodes [Hz] and weights [Hz] of the panel Gauss-Legendre rule on ``[0, f_high]``."""
    from scipy import special

    decades = np.log10(grid.f_high / grid.f_low)
    count = int(np.ceil(decades * grid.panels_per_decade)) + 1
    edges = [np.array([0.0]), np.geomspace(grid.f_low, grid.f_high, count)]
    edges.append(np.asarray(PAPER_WEIGHTING_EDGES + WK_EDGES))
    edges.append(np.asarray(extra_edges, dtype=float))
    if max_delay > 0:
        width = grid.interference_fraction / max_delay
        count = grid.interference_limit / width
        if count > MAX_INTERFERENCE_EDGES:
            raise SimulationError(
                f"the frequency quadrature would need {count:.3g} panels to resolve the "
                f"interference of road inputs {max_delay:.4g} s apart (a speed this slow), more "
                f"than {MAX_INTERFERENCE_EDGES:.0e}: use a higher speed, or method time")
        edges.append(np.arange(0.0, grid.interference_limit, width))
    edges = np.unique(np.concatenate(edges))
    edges = edges[(edges >= 0) & (edges <= grid.f_high)]
    keep = np.concatenate(([True], np.diff(edges) > 1e-12 * grid.f_high))
    edges = edges[keep]
    x, w = special.roots_legendre(grid.nodes)
    left, width = edges[:-1, None], np.diff(edges)[:, None]
    nodes = (left + 0.5 * width * (x + 1)).ravel()
    weights = (0.5 * width * w).ravel()
    return nodes, weights


def integrate_spectrum(density, nodes, weights, f_high):
    """``integral_0^inf density df`` from quadrature values plus a power-law tail.

    Beyond ``f_high`` the density is extrapolated as ``f^p`` with ``p`` from its last two nodes;
    the tail ``g(f_high) f_high / (-p - 1)`` is added where ``p < -1``.

    Parameters
    ----------
    density : ndarray (..., nf)
    nodes, weights : ndarray (nf,)
    f_high : float
        [Hz]
    """
    # row by row, not ``density @ weights``: BLAS gemv rounds a row by its position in the
    # matrix (seen: 1 ulp on an AMD EPYC), so a design's value would depend on its batch
    # (the ufuncs' own reductions: np.sum and np.clip call them, after Python wrappers that
    # cost as much as the arithmetic on a one-design batch's rows)
    total = _add_reduce(density * weights, axis=-1)
    last, before = density[..., -1], density[..., -2]
    with np.errstate(divide="ignore", invalid="ignore"):
        slope = np.log(last / before) / np.log(nodes[-1] / nodes[-2])
        at_edge = last * (f_high / nodes[-1]) ** slope
        tail = np.where((slope < -1) & (last > 0), at_edge * f_high / (-slope - 1), 0.0)
    # np.nan_to_num's values (NaN -> 0, +-inf -> +-the largest float) without its Python
    # overhead, which was a tenth of a one-design statlin evaluation
    return total + np.minimum(np.maximum(np.where(tail != tail, 0.0, tail), -_LARGEST),
                              _LARGEST)


#: The largest finite float, which :func:`integrate_spectrum` puts for an infinite tail.
_LARGEST = np.finfo(float).max

_add_reduce = np.add.reduce
_largest = np.maximum.reduce  # np.max's reduction, without its Python wrapper


@dataclass
class LinearSolution:
    """Transfer functions of a batch on a frequency grid.

    Attributes
    ----------
    frequency, weights : ndarray (nf,)
        [Hz]
    road_psd : ndarray (B, nf)
        One-sided temporal PSD of the leading contact's elevation [m^2/Hz].
    coordinates : ndarray (B, nf, n)
        Z per unit road elevation [-] or [rad/m].
    deflection : ndarray (B, nf, L)
        Link deflection per unit road elevation [-].
    occupant_acceleration : ndarray (B, nf)
        Occupant point acceleration per unit road elevation [1/s^2].
    f_high : float
        [Hz]
    """

    frequency: np.ndarray
    weights: np.ndarray
    road_psd: np.ndarray
    coordinates: np.ndarray
    deflection: np.ndarray
    occupant_acceleration: np.ndarray
    f_high: float

    def variance(self, transfer):
        """Variance of a response with transfer function ``transfer`` (B, nf)."""
        return self.variances(transfer[None])[0]

    def variances(self, transfers):
        """Variances of K responses at once, (K, B), from their transfer functions stacked
        (K, B, nf): each row integrated alike, as :meth:`variance` integrates it alone."""
        return integrate_spectrum(power_density(transfers, self.road_psd), self.frequency,
                                  self.weights, self.f_high)


def delay_phase(omega, delays):
    """Exact phase of the delayed road inputs, ``exp(-i w tau)``, (B, nf, r)."""
    return np.exp(-1j * omega[None, :, None] * delays[:, None, :])


def batch_quadrature(batch, damping=None, grid=FrequencyGrid()):
    """Quadrature nodes and weights [Hz] suited to a batch (its first system's modes)."""
    stiffness, damping_matrix = batch.matrices(damping)[:2]
    extra = modal_edges(batch.mass[0], stiffness[0], damping_matrix[0])
    return quadrature(grid, extra, float(np.max(batch.delays)))


def solve(batch, road, damping=None, grid=FrequencyGrid(), nodes=None, phase=delay_phase):
    """Frequency-domain solution of every system of a batch.

    Parameters
    ----------
    batch : SystemBatch
    road : road model with ``psd(n)``
    damping : ndarray (B, L), optional
        Link damping overriding the batch's linear damping [N s/m].
    grid : FrequencyGrid
    nodes : (ndarray, ndarray), optional
        Quadrature nodes and weights [Hz] to reuse; default :func:`batch_quadrature`.
    phase : callable
        ``phase(omega, delays)`` -> (B, nf, r) transfer of the leading contact's elevation to
        each contact's; default the exact delay (a rational approximation can be given to
        compare with a state-space model).

    Returns
    -------
    LinearSolution
    """
    keep_freed_memory()  # the solution's megabyte arrays reused, not mapped afresh (allocator)
    stiffness, damping_matrix, road_stiffness, road_damping = batch.matrices(damping)
    frequency, weights = nodes if nodes is not None else batch_quadrature(batch, damping, grid)
    n, r, links = batch.mass.shape[1], batch.delays.shape[1], batch.geometry.shape[1]
    # complex (B, nf, n, n) dynamic matrix, forcing, solution and deflections, 16 bytes each
    # entry, doubled: the truck's measured peak (tracemalloc) is 1491 bytes per system and
    # frequency, this gives 2688
    needed = 32.0 * batch.size * frequency.size * (n * n + n * r + 2 * n + links)
    budget.check_memory(
        "the frequency solution", needed,
        f"{batch.size} systems x {frequency.size} frequencies x {n} coordinates",
        "use fewer speeds or designs per run")
    omega = 2 * np.pi * frequency
    phase = phase(omega, batch.delays)  # (B, nf, r)
    dynamic = (
        stiffness[:, None]
        - omega[None, :, None, None] ** 2 * np.einsum("bn,nm->bnm", batch.mass,
                                                      np.eye(batch.mass.shape[1]))[:, None]
        + 1j * omega[None, :, None, None] * damping_matrix[:, None]
    )
    forcing = road_stiffness[:, None] + 1j * omega[None, :, None, None] * road_damping[:, None]
    rhs = np.einsum("bfnr,bfr->bfn", forcing, phase)
    coordinates = np.linalg.solve(dynamic, rhs[..., None])[..., 0]
    psd = temporal_psd(road, frequency[None, :], batch.speed[:, None])
    return linear_solution(batch, frequency, weights, coordinates, phase, psd, grid.f_high)


def power_density(transfers, psd):
    """``|transfers|^2 psd``, the response's spectral density from its transfer functions and
    the input's density, in one array: the values of ``np.abs(transfers) ** 2 * psd``
    without their temporaries [the response's unit squared per Hz]."""
    density = np.abs(transfers)
    np.square(density, out=density)
    np.multiply(density, psd, out=density)
    return density


def linear_solution(batch, frequency, weights, coordinates, phase, psd, f_high):
    """The :class:`LinearSolution` of coordinates ``Z`` (B, nf, n) with the road inputs'
    ``phase`` (B, nf, r) and the road PSD (B, nf) [m^2/Hz] on nodes ``frequency`` [Hz]."""
    omega = 2 * np.pi * frequency
    # matrix products of each system: einsum is 10-20 times slower on complex arrays
    deflection = coordinates @ batch.geometry.transpose(0, 2, 1)
    deflection -= phase @ batch.road_selection.transpose(0, 2, 1)
    occupant = -(omega**2)[None, :] * (coordinates @ batch.occupant_row[:, :, None])[..., 0]
    return LinearSolution(frequency, weights, psd, coordinates, deflection, occupant, f_high)


def linear_solution_of_rows(batch, frequency, weights, rows, inputs, psd, f_high):
    """:func:`linear_solution`'s :class:`LinearSolution` of coordinates stored as rows, ``Z``
    (B, n, nf), with the road inputs ``e`` as rows (B, r, nf), both C-contiguous.

    The link and occupant responses are real matrices (``G``, ``E``, the occupant row) applied
    to complex rows: products of the rows' (real, imaginary) pairs, a quarter of the arithmetic
    of the complex products that :func:`linear_solution`'s layout needs, with the same values
    (a zero imaginary part adds exact zeros). The coordinates and deflections are returned as
    (B, nf, n) and (B, nf, L) views of the rows.
    """
    pairs = rows.view(float)  # (B, n, 2 nf): each value's real and imaginary parts
    deflection = (batch.geometry @ pairs).view(complex)  # G Z, (B, L, nf)
    deflection -= (batch.road_selection @ inputs.view(float)).view(complex)  # - E e
    occupant = (batch.occupant_row[:, None, :] @ pairs).view(complex)[:, 0]
    occupant *= -(2 * np.pi * frequency) ** 2
    return LinearSolution(frequency, weights, psd, rows.transpose(0, 2, 1),
                          deflection.transpose(0, 2, 1), occupant, f_high)


def damper_velocity_std(solution, links):
    """Standard deviation of each listed link's relative velocity, (B, len(links)) [m/s]."""
    omega = 2 * np.pi * solution.frequency
    velocity = 1j * omega[None, :, None] * solution.deflection[:, :, list(links)]
    density = np.abs(velocity) ** 2 * solution.road_psd[:, :, None]
    density = np.moveaxis(density, 2, 1)
    return np.sqrt(integrate_spectrum(density, solution.frequency, solution.weights,
                                      solution.f_high))


def responses(batch, solution, duration, mean_deflection=None):
    """Ride responses of a linear solution (spec section 5), each an array (B,).

    Parameters
    ----------
    batch : SystemBatch
    solution : LinearSolution
    duration : float
        Evaluated duration for the Gaussian VDV estimate [s].
    mean_deflection : ndarray (B, L), optional
        Static offset of each link from the mean damper forces [m].

    Returns
    -------
    dict
        Keys and units as in :data:`ridecli.responses.UNITS`.
    """
    from scipy import special

    acceleration = solution.occupant_acceleration
    paper, wk = weightings(solution.frequency)
    suspension = list(batch.suspension.items())
    tyre_links = [link for link, _ in batch.tyres]
    # every variance in one integration (K, B, nf): the seat's three, the working spaces',
    # the tyre forces'
    # (transposed views and [None] rows: np.stack and np.moveaxis cost more than the
    # arithmetic of a one-design batch)
    # (each written into its row: np.concatenate would copy them all again)
    by_link = solution.deflection.transpose(2, 0, 1)  # (L, B, nf)
    first_tyre = 3 + len(suspension)
    transfers = np.empty((first_tyre + len(tyre_links), *acceleration.shape),
                         dtype=acceleration.dtype)
    np.multiply(acceleration, paper, out=transfers[0])
    np.multiply(acceleration, wk, out=transfers[1])
    transfers[2] = acceleration
    transfers[3:first_tyre] = by_link[[link for _, link in suspension]]
    np.multiply(batch.stiffness.T[tyre_links, :, None], by_link[tyre_links],
                out=transfers[first_tyre:])
    sigma = np.sqrt(solution.variances(transfers))
    out = {"aw_seat": sigma[0], "aw_seat_wk": sigma[1], "seat_rms": sigma[2]}
    # Gaussian a_w: E[a^4] = 3 sigma^4, so VDV = (3 sigma^4 T)^(1/4) (ISO 2631-1 clause 6.3.2)
    out["vdv"] = (3.0 * out["aw_seat_wk"] ** 4 * duration) ** 0.25
    out["crest_factor"] = np.full(batch.size, np.nan)
    mean = np.zeros(batch.geometry.shape[:2]) if mean_deflection is None else mean_deflection
    for row, (name, link) in enumerate(suspension, start=3):
        offset = mean[:, link]
        out[f"sws_{name}"] = 1e3 * np.sqrt(sigma[row] ** 2 + offset**2)
        out[f"sws_{name}_mean"] = 1e3 * offset
    ratios = {}
    for column, (_, axle) in enumerate(batch.tyres):
        ratios.setdefault(axle, []).append(sigma[first_tyre + column]
                                           / batch.wheel_load[:, column])
    for axle, values in ratios.items():
        out[f"dtl_{axle}"] = _largest(np.array(values), axis=0)
    # Gaussian tyre force: P(F_dyn > W) = Q(1/DTL); the worst tyre's fraction of time
    worst = _largest(np.array([value for values in ratios.values() for value in values]),
                     axis=0)
    with np.errstate(divide="ignore"):  # no excitation (a flat road): DTL 0, no lift-off
        out["lift_off"] = special.ndtr(-1.0 / worst)
    return out


#: Arrays computed for recent keys (node sets, delays, roads and speeds): key -> arrays, at
#: most _CACHED of them, each entry at most _REMEMBERED_BYTES (:func:`remembered`).
_REMEMBERED = {}
_CACHED = 16
_REMEMBERED_BYTES = 2**23


def remembered(key, make):
    """``make()``, a tuple of arrays (and other objects), remembered under ``key`` for the next
    calls (the last :data:`_CACHED` keys, when the arrays are small): an optimisation
    evaluates every design on the same nodes, roads and speeds. Remembered arrays are made
    read-only, since every caller shares them."""
    found = _REMEMBERED.get(key)
    if found is None:
        found = make()
        arrays = [values for values in found if isinstance(values, np.ndarray)]
        if sum(values.nbytes for values in arrays) <= _REMEMBERED_BYTES:
            if len(_REMEMBERED) >= _CACHED:
                _REMEMBERED.clear()
            for values in arrays:
                values.flags.writeable = False
            _REMEMBERED[key] = found
    return found


def weightings(frequency):
    """The paper's weighting (eq. 17) and ISO 2631-1's Wk (Annex A.2) at ``frequency`` [Hz],
    (nf,) each [-]; remembered (:func:`remembered`)."""
    return remembered(("weightings", frequency.tobytes()),
                      lambda: (paper_weighting(frequency), wk_weighting(frequency)))

"""Road excitation: ISO 8608 classes, generated and measured profiles (spec section 4).

A profile is generated over distance, not time, so that every speed of a run drives over the same
road; the contacts behind the leading one meet it delayed by their distance from it.
"""

from __future__ import annotations

import csv
import functools
import io
from dataclasses import dataclass

import numpy as np

from ridecli.budget import check_memory
from ridecli.errors import ConfigError
from ridecli.reading import PROFILE_LIMIT, excerpt, read_text

#: ISO 8608 road classes: geometric mean of Gq(n0) at n0 = 0.1 cycles/m [m^3].
ISO_8608_CLASSES = {
    "A": 16e-6,
    "B": 64e-6,
    "C": 256e-6,
    "D": 1024e-6,
    "E": 4096e-6,
    "F": 16384e-6,
    "G": 65536e-6,
    "H": 262144e-6,
}


@dataclass(frozen=True)
class RoadSpectrum:
    """ISO 8608 displacement PSD ``Gq(n) = Gq(n0) (n/n0)^-w`` and the eq. (3) cut-off.

    Parameters
    ----------
    gq_n0 : float
        Gq(n0) [m^3].
    n0 : float
        Reference spatial frequency [cycles/m].
    nq : float
        Lower cut-off spatial frequency of eq. (3) [cycles/m].
    waviness : float
        Exponent w [-].
    """

    gq_n0: float
    n0: float = 0.1
    nq: float = 0.011
    waviness: float = 2.0

    def iso(self, n):
        """The ISO 8608 line ``Gq(n0) (n/n0)^-w`` at spatial frequency ``n`` [cycles/m]: [m^3]."""
        return self.gq_n0 * (np.asarray(n, dtype=float) / self.n0) ** (-self.waviness)


@dataclass(frozen=True)
class OrnsteinUhlenbeckRoad:
    """Eq. (3) over distance: ``dq/ds = -2 pi nq q + 2 pi n0 sqrt(Gq(n0)) w(s)``.

    ``w`` is white noise of one-sided PSD 1, so the one-sided PSD is
    ``Gq(n0) n0^2 / (n^2 + nq^2)``, the ISO line for ``n >> nq`` (spec section 4).
    """

    spectrum: RoadSpectrum

    def __post_init__(self):
        if self.spectrum.waviness != 2.0:
            raise ConfigError(
                "road: the 'ou' method (eq. 3) produces waviness w = 2 only; use method "
                f"'spectral' for w = {self.spectrum.waviness}"
            )

    @property
    def variance(self):
        """Stationary variance ``pi n0^2 Gq(n0) / (2 nq)`` [m^2]."""
        s = self.spectrum
        return np.pi * s.n0**2 * s.gq_n0 / (2.0 * s.nq)

    def psd(self, n):
        """One-sided displacement PSD at spatial frequency ``n`` [cycles/m]: [m^3]."""
        s = self.spectrum
        n = np.asarray(n, dtype=float)
        return s.gq_n0 * s.n0**2 / (n**2 + s.nq**2)

    def generate(self, length, dx, rng, count=1, recursion=None):
        """Exact discretisation of the OU process, started in its stationary distribution.

        ``q_{k+1} = rho q_k + sqrt(var (1 - rho^2)) xi_k`` with ``rho = exp(-2 pi nq dx)`` holds
        for any step ``dx``.

        Parameters
        ----------
        length : float
            [m]
        dx : float
            Sample spacing [m].
        rng : numpy.random.Generator
        count : int
            Number of independent profiles.
        recursion : callable, optional
            As :meth:`pieces`' (the same bits whichever computes them).

        Returns
        -------
        ndarray (count, n_samples)
            Elevations [m] at ``s = 0, dx, 2 dx, ...``.
        """
        samples = int(np.ceil(length / dx)) + 1
        profiles = np.empty((count, samples))
        for row in profiles:  # into the output piece by piece: no copy of the whole road
            first = 0
            for piece in self.pieces(samples, dx, rng, recursion):
                row[first:first + piece.size] = piece
                first += piece.size
        return profiles

    def pieces(self, samples, dx, rng, recursion=None):
        """The ``samples`` elevations of one profile of :meth:`generate`, drawn and filtered
        in consecutive pieces of :data:`GENERATION_PIECE` samples (the last one shorter).

        A long road needs the memory of a piece, not copies of the road (the time method's
        long drives not the road at all: :mod:`ridecli.road_stream`); the normals come from
        ``rng`` in the order one draw of the whole row gives them, and the recursion carries
        y_(k-1) over (x_k + rho y_(k-1)): every piece is the single draw's to the bit.

        Parameters
        ----------
        samples : int
            Samples of the whole profile.
        dx : float
            Sample spacing [m].
        rng : numpy.random.Generator
        recursion : callable, optional
            ``recursion(x, rho)`` computing :func:`first_order_recursion`'s bits (the compiled
            :func:`ridecli.solvers.recursion.first_order_recursion`); default that function,
            chosen by the whole profile's size.

        Yields
        ------
        ndarray
            The next elevations [m], in order from ``s = 0``.
        """
        rho = float(np.exp(-2.0 * np.pi * self.spectrum.nq * dx))
        step_scale = np.sqrt(self.variance * (1.0 - rho**2))
        long = samples > PYTHON_RECURSION_LIMIT  # as if filtered whole
        previous = 0.0
        for first in range(0, samples, GENERATION_PIECE):
            piece = rng.standard_normal(min(GENERATION_PIECE, samples - first))
            if first == 0:
                piece[1:] *= step_scale
                piece[0] *= np.sqrt(self.variance)
            else:
                piece *= step_scale
                piece[0] += rho * previous
            piece = (first_order_recursion(piece, rho, long) if recursion is None
                     else recursion(piece, rho))
            previous = piece[-1]
            yield piece


#: Samples of road drawn and filtered at a time by :meth:`OrnsteinUhlenbeckRoad.generate`.
GENERATION_PIECE = 1 << 16

#: Samples up to which :func:`first_order_recursion` runs in Python rather than importing
#: scipy.signal: at about 0.2 s per million samples, 2 million cost what the import does
#: (0.4-0.6 s on this project's host, 2026-12-16).
PYTHON_RECURSION_LIMIT = 2_000_000


def first_order_recursion(x, rho, scipy=None):
    """``y_0 = x_0``, ``y_k = x_k + rho y_(k-1)`` along the last axis, bit for bit as
    ``scipy.signal.lfilter([1], [1, -rho], x, axis=-1)``.

    The same floating-point operations in the same order as lfilter's, run as a ufunc's
    accumulation in Python for up to :data:`PYTHON_RECURSION_LIMIT` samples, so that a short
    time-domain run does not import scipy.signal; lfilter itself above that.

    Parameters
    ----------
    x : ndarray
        Innovations, any unit [u].
    rho : float
        Recursion coefficient [-].
    scipy : bool, optional
        Use lfilter whatever the size (True) or never (False); default: above the limit.

    Returns
    -------
    ndarray
        The filtered sequence, shape and unit of ``x`` [u].
    """
    if x.size > PYTHON_RECURSION_LIMIT if scipy is None else scipy:
        from scipy import signal

        return signal.lfilter([1.0], [1.0, -rho], x, axis=-1)
    step = np.frompyfunc(lambda previous, value: value + rho * previous, 2, 1)
    return step.accumulate(x.astype(object), axis=-1).astype(float)


@dataclass(frozen=True)
class SpectralRoad:
    """Sum of harmonics with random phases, amplitudes from the ISO 8608 line.

    Harmonics at ``n_k = k / L`` inside ``[n_min, n_max]`` with amplitude
    ``sqrt(2 Gq(n_k) dn)``; summed exactly on the sample grid by an inverse FFT.

    Parameters
    ----------
    spectrum : RoadSpectrum
    n_min, n_max : float
        Band of the synthesis [cycles/m].
    """

    spectrum: RoadSpectrum
    n_min: float = 0.011
    n_max: float = 10.0

    def psd(self, n):
        """One-sided displacement PSD at spatial frequency ``n`` [cycles/m]: [m^3]."""
        n = np.asarray(n, dtype=float)
        inside = (n >= self.n_min) & (n <= self.n_max)
        return np.where(inside, self.spectrum.iso(np.where(inside, n, 1.0)), 0.0)

    @property
    def variance(self):
        """Variance of the band-limited ISO line [m^2]."""
        from scipy import integrate

        value, _ = integrate.quad(self.spectrum.iso, self.n_min, self.n_max, limit=200)
        return value

    def generate(self, length, dx, rng, count=1):
        """Generate ``count`` profiles; see :meth:`OrnsteinUhlenbeckRoad.generate`."""
        if self.n_max > 0.5 / dx:
            raise ConfigError(
                f"road: spectral n_max = {self.n_max} cycles/m exceeds the Nyquist frequency "
                f"{0.5 / dx:g} cycles/m of dx = {dx} m"
            )
        samples = int(np.ceil(length / dx)) + 1
        period = samples * dx
        k = np.arange(samples // 2 + 1)
        n = k / period
        amplitude = np.sqrt(2.0 * self.psd(n) / period)
        phases = rng.uniform(0.0, 2.0 * np.pi, size=(count, k.size))
        coefficients = 0.5 * samples * amplitude * np.exp(1j * phases)
        return np.fft.irfft(coefficients, n=samples, axis=1)


@dataclass(frozen=True)
class MeasuredRoad:
    """A measured profile read from a CSV file, resampled to a uniform spacing.

    Parameters
    ----------
    distance : ndarray
        Strictly increasing distances [m].
    elevation : ndarray
        Elevations [m].
    source : str
        The file it came from.
    """

    distance: np.ndarray
    elevation: np.ndarray
    source: str = ""

    def psd(self, n):
        """Smoothed Welch estimate of the one-sided displacement PSD at ``n`` [cycles/m]: [m^3].

        Welch over segments of about 300 m (at least eight per profile), then averaged in bands
        of 1/24 decade and interpolated in log-log: the frequency methods sample the PSD at a
        few hundred points, where a raw periodogram bin would scatter by tens of per cent.
        """
        return np.exp(np.interp(np.log(np.maximum(n, 1e-300)), *self._log_spectrum,
                                left=-np.inf, right=-np.inf))

    @functools.cached_property
    def _log_spectrum(self):
        """Band-averaged Welch spectrum as (log n, log G)."""
        from scipy import signal

        spacing = float(np.median(np.diff(self.distance)))
        uniform = np.arange(self.distance[0], self.distance[-1], spacing)
        values = np.interp(uniform, self.distance, self.elevation)
        segment = int(2 ** np.ceil(np.log2(300.0 / spacing)))
        segment = max(16, min(segment, values.size // 8))
        frequency, density = signal.welch(values, fs=1.0 / spacing, nperseg=segment)
        frequency, density = frequency[1:], density[1:]
        bands = np.floor(24 * np.log10(frequency / frequency[0])).astype(int)
        counts = np.bincount(bands)
        used = counts > 0
        centre = np.bincount(bands, np.log(frequency))[used] / counts[used]
        with np.errstate(divide="ignore"):  # a flat profile has no power: log 0, PSD 0
            level = np.log(np.bincount(bands, density)[used] / counts[used])
        return centre, level

    @property
    def length(self):
        """Length of the profile [m]."""
        return float(self.distance[-1] - self.distance[0])

    def generate(self, length, dx, rng, count=1):
        """Resample the measured profile (the same for every realisation) to spacing ``dx``."""
        if length > self.length:
            raise ConfigError(
                f"{self.source}: the measured profile is {self.length:g} m long, the run needs "
                f"{length:g} m (shorten the duration or lower the speed)"
            )
        grid = self.distance[0] + np.arange(int(np.ceil(length / dx)) + 1) * dx
        profile = np.interp(grid, self.distance, self.elevation)
        return np.repeat(profile[None, :], count, axis=0)


#: Peak memory of parsing a profile per character of its CSV text [bytes]: the text, the rows
#: as Python strings and floats; measured 296 MB for a 34 MiB file (8.3 per character).
PARSE_FACTOR = 10

#: Most samples of a measured profile resampled at its median spacing (twice the rows a
#: profile file may have): a profile with one far outlying distance made 1e8 samples.
PROFILE_SAMPLES = 2e7


def read_profile_csv(path):
    """Read a CSV profile with columns distance [m], elevation [m].

    A header line is optional. Errors name the file and the row.

    Returns
    -------
    MeasuredRoad
    """
    text = read_text(path, "road profile", PROFILE_LIMIT)
    check_memory(f"{path}: parsing the road profile", PARSE_FACTOR * len(text),
                 f"{len(text)} characters x {PARSE_FACTOR} bytes each, measured",
                 "resample the profile to a coarser spacing or a shorter length")
    distance, elevation = [], []
    rows = csv.reader(io.StringIO(text, newline=""))
    for number, row in enumerate(_rows(rows, path), start=1):
        if not row or all(not cell.strip() for cell in row):
            continue
        if len(row) < 2:
            raise ConfigError(f"{path}: row {number}: expected 'distance,elevation', got "
                              f"{excerpt(','.join(row))}")
        try:
            d, e = float(row[0]), float(row[1])
        except ValueError:
            if number == 1 and not distance:
                continue  # header
            raise ConfigError(
                f"{path}: row {number}: expected two numbers, got {excerpt(','.join(row))}"
            ) from None
        if not (np.isfinite(d) and np.isfinite(e)):
            raise ConfigError(f"{path}: row {number}: values must be finite")
        if distance and d <= distance[-1]:
            raise ConfigError(f"{path}: row {number}: distance must increase, got {d}")
        distance.append(d)
        elevation.append(e)
    if len(distance) < 16:
        raise ConfigError(f"{path}: a road profile needs at least 16 rows, found {len(distance)}")
    spacing = float(np.median(np.diff(distance)))
    samples = (distance[-1] - distance[0]) / spacing
    if samples > PROFILE_SAMPLES:  # the PSD resamples the profile at its median spacing
        raise ConfigError(f"{path}: expected a profile of at most {PROFILE_SAMPLES:.0e} samples "
                          f"at its median spacing {spacing:g} m, got {samples:.3g} over "
                          f"{distance[-1] - distance[0]:g} m (a gap in the distances?)")
    return MeasuredRoad(np.asarray(distance), np.asarray(elevation), source=str(path))


def _rows(reader, path):
    """The rows of a CSV reader; a malformed row (e.g. a cell beyond the csv module's field
    limit) is a ConfigError naming the file and the row."""
    while True:
        try:
            row = next(reader)
        except StopIteration:
            return
        except csv.Error as error:
            raise ConfigError(f"{path}: row {reader.line_num}: malformed CSV ({error})") from None
        yield row


def temporal_psd(road, frequency, speed):
    """One-sided PSD in time of the elevation under a contact at ``speed``.

    ``G(f) = Gq(f/u) / u``.

    Parameters
    ----------
    road : road model with ``psd(n)``
    frequency : ndarray
        [Hz]
    speed : float or ndarray
        [m/s]

    Returns
    -------
    ndarray
        [m^2/Hz]
    """
    return road.psd(frequency / speed) / speed

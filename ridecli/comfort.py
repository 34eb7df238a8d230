"""Frequency weightings and comfort measures of ISO 2631-1:1997 and of the paper."""

from __future__ import annotations

import functools

import numpy as np

#: Comfort reactions of ISO 2631-1:1997 Annex C.2.3 as (lower, upper, label) [m/s^2].
#: The standard's bands overlap; a value inside two bands is reported with both labels.
COMFORT_BANDS = (
    (0.0, 0.315, "not uncomfortable"),
    (0.315, 0.63, "a little uncomfortable"),
    (0.5, 1.0, "fairly uncomfortable"),
    (0.8, 1.6, "uncomfortable"),
    (1.25, 2.5, "very uncomfortable"),
    (2.0, np.inf, "extremely uncomfortable"),
)

#: Edges of the paper's asymptotic weighting, eqs. (16)-(17) [Hz].
PAPER_WEIGHTING_EDGES = (0.5, 2.0, 4.0, 12.5, 80.0)

#: Corner frequencies of ISO 2631-1 Wk [Hz]: the band-limiting and weighting filters' edges.
WK_EDGES = (0.4, 2.37, 3.35, 12.5, 100.0)


def paper_weighting(frequency):
    """The paper's asymptotic vertical weighting W(f), eq. (17) [-].

    0.5 on 0.5-2 Hz, f/4 on 2-4 Hz, 1 on 4-12.5 Hz, 12.5/f on 12.5-80 Hz, 0 outside.
    """
    f = np.asarray(frequency, dtype=float)
    weight = np.zeros_like(f)
    weight = np.where((f >= 0.5) & (f < 2.0), 0.5, weight)
    weight = np.where((f >= 2.0) & (f < 4.0), f / 4.0, weight)
    weight = np.where((f >= 4.0) & (f < 12.5), 1.0, weight)
    weight = np.where((f >= 12.5) & (f <= 80.0), 12.5 / np.where(f > 0, f, 1.0), weight)
    return weight


def _second_order(s, f, q):
    """Denominator ``1 + s/(q w) + (s/w)^2`` of a second-order section with ``w = 2 pi f``."""
    w = 2 * np.pi * f
    return 1.0 + s / (q * w) + (s / w) ** 2


def wk_response(frequency):
    """Complex frequency response of the ISO 2631-1:1997 Wk filter (Annex A.2) [-].

    Product of the band limiting high-pass (0.4 Hz) and low-pass (100 Hz), both Butterworth
    with Q = 1/sqrt(2), the acceleration-velocity transition (f3 = f4 = 12.5 Hz, Q4 = 0.63) and
    the upward step (f5 = 2.37 Hz, Q5 = 0.91, f6 = 3.35 Hz, Q6 = 0.91). Applied exactly in the
    frequency domain, so no bilinear-transform warping arises at any sample rate.
    """
    f = np.asarray(frequency, dtype=float)
    s = 2j * np.pi * f
    q_butterworth = 1 / np.sqrt(2)
    w1 = 2 * np.pi * 0.4
    high_pass = (s / w1) ** 2 / _second_order(s, 0.4, q_butterworth)
    low_pass = 1.0 / _second_order(s, 100.0, q_butterworth)
    transition = (1.0 + s / (2 * np.pi * 12.5)) / _second_order(s, 12.5, 0.63)
    # (s^2 + s w5/Q5 + w5^2) / (s^2 + s w6/Q6 + w6^2): gain (f5/f6)^2 at DC, 1 at high f
    upward_step = (2.37 / 3.35) ** 2 * _second_order(s, 2.37, 0.91) / _second_order(s, 3.35, 0.91)
    return high_pass * low_pass * transition * upward_step


def wk_weighting(frequency):
    """Magnitude of the ISO 2631-1 Wk weighting [-]."""
    return np.abs(wk_response(frequency))


def comfort_band(aw):
    """ISO 2631-1 Annex C comfort reaction for a weighted RMS acceleration ``aw`` [m/s^2]."""
    if not np.isfinite(aw):
        return "undefined"
    labels = [label for low, high, label in COMFORT_BANDS if low <= aw < high]
    return " / ".join(labels)


def weighted_history(acceleration, sample_rate, weighting="wk", spectrum=None):
    """Frequency-weighted acceleration history, the weighting applied exactly by FFT.

    Parameters
    ----------
    acceleration : ndarray (..., n)
        Acceleration samples [m/s^2].
    sample_rate : float
        [Hz]
    weighting : {"wk", "paper"}
    spectrum : ndarray (..., n // 2 + 1), optional
        ``numpy.fft.rfft(acceleration, axis=-1)`` when the caller has it already.

    Returns
    -------
    ndarray (..., n)
        Weighted acceleration [m/s^2].
    """
    n = acceleration.shape[-1]
    frequency = np.fft.rfftfreq(n, 1.0 / sample_rate)
    response = wk_response(frequency) if weighting == "wk" else paper_weighting(frequency)
    if spectrum is None:
        spectrum = np.fft.rfft(acceleration, axis=-1)
    return history_from_spectrum(spectrum, response, n)


def history_from_spectrum(spectrum, response, n, overwrite=False):
    """The history of ``n`` samples whose rfft is ``spectrum`` times ``response``;
    ``overwrite``: the product written over ``spectrum`` (the same bits, without a fresh
    array of the spectrum's size: in a process whose C allocator maps such arrays afresh, their
    page faults cost a third of the inverse FFT, issue 13)."""
    product = np.multiply(spectrum, response, out=spectrum if overwrite else None)
    return np.fft.irfft(product, n=n, axis=-1)


def fourth_power_sum(weighted, square=None, overwrite=False):
    """Sum of ``weighted**4`` along the last axis, a^4 taken as (a^2)^2: within 2 ulp of
    numpy's ``pow`` (itself not the same to the bit on every CPU: its vector path rounds
    differently from its scalar one), at a tenth of its cost; ``pow`` was two thirds of a
    whole record's seat statistics (issue 13). ``square``: ``weighted * weighted`` when the
    caller has it already; ``overwrite``: the fourth powers written over it (the same bits,
    without a fresh array)."""
    if square is None:
        square = weighted * weighted
    return np.sum(np.multiply(square, square, out=square if overwrite else None), axis=-1)


def peak_magnitude(values):
    """``max |values|`` along the last axis, as the larger of the maximum and the negated
    minimum (the same value, without the array of magnitudes)."""
    return np.maximum(np.max(values, axis=-1), -np.min(values, axis=-1))


def vibration_dose_value(weighted, sample_rate, square=None, overwrite=False):
    """VDV = (integral a_w^4 dt)^(1/4), ISO 2631-1 clause 6.3.2 [m/s^1.75]; ``square`` and
    ``overwrite`` as :func:`fourth_power_sum`'s."""
    return (fourth_power_sum(weighted, square, overwrite) / sample_rate) ** 0.25


#: Integration time of the running RMS for the MTVV, ISO 2631-1:1997 clause 6.3.1 [s].
RUNNING_RMS_TIME = 1.0

#: Ratios above which ISO 2631-1:1997 clause 6.3.3 says the basic method (aw)
#: underestimates the effect of shocks: MTVV / aw and VDV / (aw T^(1/4)) [-].
MTVV_RATIO_LIMIT = 1.5
VDV_RATIO_LIMIT = 1.75


def running_rms(weighted, sample_rate, integration_time=RUNNING_RMS_TIME):
    """Running RMS with linear integration, ISO 2631-1:1997 clause 6.3.1:
    ``a_w(t0) = [1/tau integral_{t0 - tau}^{t0} a_w(t)^2 dt]^(1/2)``.

    Evaluated at every sample ``t0`` from one full integration time on (the integral before
    the record starts is undefined), as the mean of the ``tau f_s`` squared samples up to it.

    Parameters
    ----------
    weighted : ndarray (..., n)
        Weighted acceleration [m/s^2].
    sample_rate : float
        [Hz]
    integration_time : float
        tau [s]; the standard recommends 1 s.

    Returns
    -------
    ndarray (..., n - window + 1)
        [m/s^2]
    """
    window = int(round(integration_time * sample_rate))
    if not 1 <= window <= weighted.shape[-1]:
        raise ValueError(f"the running RMS over {integration_time:g} s needs at least "
                         f"{window} samples, got {weighted.shape[-1]}")
    total = np.cumsum(weighted**2, axis=-1)
    zero = np.zeros(weighted.shape[:-1] + (1,))
    total = np.concatenate((zero, total), axis=-1)
    mean_square = (total[..., window:] - total[..., :-window]) / window
    return np.sqrt(np.maximum(mean_square, 0.0))  # rounding of the difference: never below 0


def maximum_transient_vibration_value(weighted, sample_rate):
    """MTVV, the largest 1 s running RMS, ISO 2631-1:1997 clause 6.3.1 [m/s^2]."""
    return np.max(running_rms(weighted, sample_rate), axis=-1)


def crest_factor(weighted, square=None):
    """Crest factor: peak over RMS of the weighted acceleration, ISO 2631-1 clause 6.2.1 [-];
    ``square``: ``weighted**2`` when the caller has it already."""
    rms = np.sqrt(np.mean(weighted**2 if square is None else square, axis=-1))
    return peak_magnitude(weighted) / rms


def band_mean_square(signal_values, sample_rate, weight_function, spectrum=None):
    """Mean square of a weighted signal from its one-sided periodogram (Parseval).

    Computes ``sum_k W(f_k)^2 P_k`` over the record's Fourier bins, the discrete form of
    ``integral W(f)^2 G(f) df`` (eq. 15), where ``P_k`` is the one-sided periodogram times the
    bin width.

    Parameters
    ----------
    signal_values : ndarray (..., n)
    sample_rate : float
        [Hz]
    weight_function : callable
        W(f) [-] at frequency [Hz].
    spectrum : ndarray (..., n // 2 + 1), optional
        ``numpy.fft.rfft(signal_values, axis=-1)`` when the caller has it already.

    Returns
    -------
    ndarray (...)
        Mean square in the signal's unit squared.
    """
    n = signal_values.shape[-1]
    if spectrum is None:
        spectrum = np.fft.rfft(signal_values, axis=-1)
    frequency = np.fft.rfftfreq(n, 1.0 / sample_rate)
    return weighted_mean_square(one_sided_power(spectrum, n),
                                np.abs(weight_function(frequency)) ** 2)


def one_sided_power(spectrum, n):
    """One-sided periodogram times the bin width of a record of ``n`` samples whose rfft is
    ``spectrum``, ``P_k`` of :func:`band_mean_square` [the signal's unit squared]."""
    power = np.abs(spectrum)
    np.square(power, out=power)  # in place: the bits of abs ** 2 / n ** 2, in one array
    power /= n**2
    power[..., 1 : (n + 1) // 2] *= 2.0  # one-sided: fold the negative frequencies
    return power


def weighted_mean_square(power, square_weight):
    """``sum_k W_k^2 P_k`` (eq. 15) of a periodogram ``power`` and a weighting's squared
    magnitude ``square_weight`` (``W_k^2``) at its bins."""
    return np.sum(power * square_weight, axis=-1)


#: Rows of a record whose statistics are computed together (:func:`seat_statistics`,
#: :class:`ridecli.seat_stream.SeatStream`): their spectra, weighted histories and powers
#: (about 2 MB for 2 rows of 86,400 samples) stay in the core's cache between the passes,
#: where 40 rows at once stream every pass from memory. Each row's FFT and sums are its own,
#: so the chunks give the bits of the whole array. 40 records of 55,000 samples cost 48.5 ms
#: of CPU against 63.8 ms 8 rows at a time, a streamed one of 235,000 334 against 388 ms
#: (medians of 11 interleaved rounds, one core, 2026-12-17, each block then weighted over
#: itself and its overlap; issue 13) [-].
STATISTICS_ROWS = 2


def row_chunks(rows):
    """Slices of ``rows`` rows, :data:`STATISTICS_ROWS` at a time."""
    return [slice(first, first + STATISTICS_ROWS) for first in range(0, rows, STATISTICS_ROWS)]


def weightings_at(length, sample_rate):
    """Wk's complex response (Annex A.2) and the squared magnitudes of the paper's weighting
    (eq. 17) and of Wk at the bins of an rfft of ``length`` samples (:func:`weighted_mean_square`'s
    ``square_weight``), read-only: computed afresh, they cost 8 % of a streamed record's
    statistics, whose few lengths recur in every block (:data:`recurring_weightings`; a
    record's last block keeps its own, :class:`ridecli.seat_stream.SeatStream`; issue 13)."""
    frequency = np.fft.rfftfreq(length, 1.0 / sample_rate)
    response = wk_response(frequency)
    shared = (response, np.abs(paper_weighting(frequency)) ** 2, np.abs(response) ** 2)
    for values in shared:
        values.flags.writeable = False
    return shared


#: :func:`weightings_at` computed once per length in a process, for whole records (one
#: length a run, recurring in every batch).
weightings = functools.lru_cache(maxsize=16)(weightings_at)

#: :func:`weightings_at` of the FFT lengths that recur in every streamed record at a sample
#: rate, kept for the process (:class:`ridecli.seat_stream.SeatStream`): a whole block's
#: periodograms and the overlap-save of a block's start (with the memory before the record,
#: or with the previous block's end), 65,536, 20,480 and 24,576 samples at 1 kHz (1.8 MB). It
#: holds at most 6 entries (two sample rates) of 32 bytes per bin, each of at most a block:
#: 1.05 MB each, 6.3 MB in all, up to 1.07 kHz, and proportionally more above, where a block
#: grows with the sample rate (:func:`ridecli.solvers.blocks.block_length`). A record's last
#: block, whose length varies, keeps its own for the record's life instead: held here, every
#: length of every record's last block would stay (issue 13).
recurring_weightings = functools.lru_cache(maxsize=6)(weightings_at)


def seat_statistics(acceleration, sample_rate):
    """The time method's seat responses from whole records (each record's own periodogram and
    its Wk-weighted history by FFT over the record), a few rows at a time
    (:func:`row_chunks`).

    Parameters
    ----------
    acceleration : ndarray (B, n)
        Seat acceleration after the transient [m/s^2].
    sample_rate : float
        [Hz]

    Returns
    -------
    dict
        ``aw_seat`` (eqs. 15-17), ``aw_seat_wk`` (ISO 2631-1 clause 6.4.2) and ``seat_rms``
        [m/s^2], ``vdv`` (clause 6.3.2) [m/s^1.75], ``crest_factor`` (clause 6.2.1) [-], each
        (B,); the crest factor is NaN without motion (0 / 0).
    """
    n = acceleration.shape[-1]
    response, paper, wk = weightings(n, sample_rate)  # once for the history and both aw
    keys = ("aw_seat", "aw_seat_wk", "seat_rms", "vdv", "crest_factor")
    out = {key: np.empty(acceleration.shape[0]) for key in keys}
    for rows in row_chunks(acceleration.shape[0]):
        record = acceleration[rows]
        spectrum = np.fft.rfft(record, axis=-1)  # one FFT for the three statistics
        power = one_sided_power(spectrum, n)  # once for both periodogram sums
        weighted = history_from_spectrum(spectrum, response, n, overwrite=True)
        square = weighted * weighted  # once for the crest factor's RMS and the VDV
        with np.errstate(invalid="ignore"):  # no motion (a flat road): peak / RMS is 0 / 0
            out["crest_factor"][rows] = crest_factor(weighted, square)
        out["aw_seat"][rows] = np.sqrt(weighted_mean_square(power, paper))
        out["aw_seat_wk"][rows] = np.sqrt(weighted_mean_square(power, wk))
        out["seat_rms"][rows] = np.sqrt(np.mean(record**2, axis=1))
        out["vdv"][rows] = vibration_dose_value(weighted, sample_rate, square, overwrite=True)
    return out


#: Record before a streamed block that its Wk weighting sees (the filter's memory) [s]. The sampled
#: response's tail beyond it (the inverse FFT of Annex A.2's exact response at 1 kHz over 2^22
#: samples; L2 norm beyond t against the whole) is 4.62e-5 at 4.096 s, 1.89e-5 at 6.144 s, 1.63e-5
#: at 8.192 s, 1.33e-5 at 12.288 s and 1.15e-5 at 16.384 s (the memory before issue 13's fifth
#: round): the slowest pole, the 0.4 Hz Butterworth high-pass, decays as exp(-2 pi 0.4 t / sqrt 2),
#: 4.8e-7 at 8.192 s, and rules up to about 6 s; beyond, the tail is the 1/k of the sampled
#: response's Nyquist edge (|h_k| ~ 3e-4 / k at 1 kHz), which halves only as the memory quadruples.
#: The lookahead's side of that tail is 2.31e-5, above the memory's at 500 Hz, 1 kHz and 2 kHz
#: (tests/validation/test_wk_memory_tail.py); both sides together 2.83e-5 at 8.192 s against 2.58e-5
#: at 16.384 s: seat-like records within 1e-5 at 1 kHz (4.1e-7 measured), white noise's VDV within
#: 3e-7 but its crest factor up to 1.5e-5 (its peak sample carries the tail's ~2.8e-5 of the
#: weighted RMS, over a crest of ~4.5; the same with 16.384 s). The shorter memory makes a block's
#: start weighted over 20,480 or 24,576 samples (the first block, a later one) where it was 36,864
#: or 40,960, and the last block's FFT 62,208 where it was 72,000 (a 120 s drive at 1 kHz: 12 % of a
#: streamed record's statistics, which moved by 2.2e-9 in VDV and 2.3e-9 in crest factor). That
#: bound is for 1 kHz: at 500 Hz and below, white noise (energy up to the Nyquist edge) put the
#: streamed crest factor up to 1.35e-4 off one FFT of the record held at rest with the 16.384 s
#: memory, 6.7e-5 with 8.192 s (150 s, 12 rows, 250 Hz to 2 kHz; VDV within 3.2e-7; its peak sample
#: decides the crest factor, which moves either way), and seat-like records stay within 1.2e-6
#: (tests/validation/test_seat_stream_odd_lengths.py holds seat-like records at 500 Hz and 2 kHz to
#: 1e-5).
WK_MEMORY = 8.192

#: Record after a streamed block that its Wk weighting sees [s]: the non-causal half of the
#: same 1/k tail (the exact response sampled up to the Nyquist frequency is not causal).
WK_LOOKAHEAD = 4.096


def fast_length(samples):
    """The smallest length of prime factors 2, 3 and 5 only, at least ``samples`` [-]."""
    best = 1 << max(samples - 1, 0).bit_length()
    five = 1
    while five < best:
        three = five
        while three < best:
            length = three
            while length < samples:
                length *= 2
            best = min(best, length)
            three *= 3
        five *= 5
    return best


def fast_length_below(samples):
    """The largest length of prime factors 2, 3, 5 and 7 only (radices with their own pass in
    pocketfft), at most ``samples`` (>= 1) [-]."""
    best = 1
    seven = 1
    while seven <= samples:
        five = seven
        while five <= samples:
            three = five
            while three <= samples:
                length = three
                while 2 * length <= samples:
                    length *= 2
                best = max(best, length)
                three *= 3
            five *= 5
        seven *= 7
    return best

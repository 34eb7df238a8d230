"""The seat responses of a long record given block by block (issue 13): the streamed form of
:func:`ridecli.comfort.seat_statistics`, in memory bounded by a block."""

from __future__ import annotations

import numpy as np

from ridecli.comfort import (
    WK_LOOKAHEAD,
    WK_MEMORY,
    fast_length,
    fourth_power_sum,
    history_from_spectrum,
    one_sided_power,
    peak_magnitude,
    recurring_weightings,
    row_chunks,
    weighted_mean_square,
    weightings_at,
)


class SeatStream:
    """The seat responses of :func:`seat_statistics` from a record given block by block, in
    memory bounded by a block (the time method's long records, issue 13).

    - ``aw_seat``, ``aw_seat_wk``: the mean of the blocks' periodograms weighted by their
      lengths (Welch's method with a rectangular window and no overlap), each block's mean
      square by :func:`band_mean_square` (Parseval, eq. 15), over the whole block or the
      samples from its start that :meth:`add` is given;
    - ``seat_rms``: the running sum of squares;
    - ``vdv``, ``crest_factor``: from the Wk-weighted history, each weighted sample seeing
      :data:`WK_MEMORY` of record before it and :data:`WK_LOOKAHEAD` after it: the middle
      of a block from its periodograms' FFT, the rest by FFT over the samples with that
      record beside them, of which their part is kept (overlap-save; :meth:`add`). Before
      the record the filter rests on its first sample (held constant, to which Wk's gain is
      0), so that no step enters at the start; the whole record's FFT instead joins its end
      to its start, and the jump there puts a spurious peak in its first samples.

    Each step runs over a few rows at a time (:func:`ridecli.comfort.row_chunks`), with the
    weightings at each FFT length computed once (:meth:`weightings`).

    Parameters
    ----------
    systems : int
        Rows of every block.
    sample_rate : float
        [Hz]
    """

    def __init__(self, systems, sample_rate):
        self.sample_rate = sample_rate
        self.memory = int(np.ceil(WK_MEMORY * sample_rate))
        self.lookahead = int(np.ceil(WK_LOOKAHEAD * sample_rate))
        self.pending = None  # memory, then samples not yet weighted; set by the first block
        self.count = 0
        self.periodogram_count = 0  # the samples of the periodograms
        self.paper_sum = np.zeros(systems)
        self.wk_sum = np.zeros(systems)
        self.square_sum = np.zeros(systems)
        self.weighted_square_sum = np.zeros(systems)
        self.weighted_fourth_sum = np.zeros(systems)
        self.weighted_peak = np.zeros(systems)
        self.weighting_cache = {}  # the last block's FFT length -> comfort.weightings_at

    def add(self, block, periodogram=None, last=False):
        """Account for the next block of the record, (systems, n) [m/s^2]; its periodograms
        (``aw_seat``, ``aw_seat_wk``) over its first ``periodogram`` samples (default all:
        the time solver passes :func:`fast_length_below`, so that no periodogram's FFT has
        a large prime factor, which costs pocketfft up to 9 times as much). ``last``: the
        record ends with it, so that it is weighted to its end at once, with what is
        pending (one pair of FFTs, where its middle, its start and its end in
        :meth:`finish` cost an inverse FFT and two pairs).

        When the periodograms' samples are longer than the weighting's overlap (memory and
        lookahead), the middle of their Wk-weighted history comes from the periodograms'
        FFT: it weights those samples as if they were periodic, and a sample at least
        :data:`WK_MEMORY` after their start and :data:`WK_LOOKAHEAD` before their end sees
        only them within those spans, the truncation every weighted sample has. The samples
        around their start, with what was pending, are weighted by FFT over about
        ``2 (memory + lookahead)`` samples (:meth:`_weigh`), those around their end with the
        next block's start (or at :meth:`finish`): a block's weighting costs an inverse FFT
        of its periodograms' length and a pair of FFTs of twice the overlap, where weighting
        the block with its overlap cost a pair over 1.31 blocks (issue 13)."""
        n = block.shape[1]
        self.count += n
        used = n if periodogram is None else periodogram
        self.periodogram_count += used
        if self.pending is None:  # the filter at rest on the first sample (a read-only view)
            self.pending = np.broadcast_to(block[:, :1].copy(), (block.shape[0], self.memory))
        overlap = self.memory + self.lookahead
        middle = used > overlap and not last  # weighted from the periodograms' FFT
        if middle:  # what is pending, then the block's first memory
            self._weigh(self.pending.shape[1], block[:, :overlap], recurring=True)
        response, paper, wk = self.weightings(used, recurring=not last)
        for rows in row_chunks(block.shape[0]):
            spectrum = np.fft.rfft(block[rows, :used], axis=-1)
            power = one_sided_power(spectrum, used)
            self.paper_sum[rows] += used * weighted_mean_square(power, paper)
            self.wk_sum[rows] += used * weighted_mean_square(power, wk)
            self.square_sum[rows] += np.sum(block[rows] ** 2, axis=1)
            if middle:
                weighted = history_from_spectrum(spectrum, response, used, overwrite=True)
                self._accumulate(rows, weighted[:, self.memory:used - self.lookahead])
        if middle:  # the end's memory and lookahead (and beyond the periodograms) pending
            self.pending = block[:, used - overlap:].copy()
            return
        ready = self.pending.shape[1] + n - (self.memory if last else overlap)
        if ready > 0:
            self._weigh(ready, block)
        else:
            self.pending = np.concatenate((self.pending, block), axis=1)

    def weightings(self, length, recurring=False):
        """:func:`ridecli.comfort.weightings_at` at ``length``: from the process's
        :data:`ridecli.comfort.recurring_weightings` for a length that recurs in every
        record (``recurring``: a whole block's periodograms, a block's start), else computed
        once for this record (its last block's) and let go with it: a process-wide cache
        would hold every length of every record's last block."""
        if recurring:
            return recurring_weightings(length, self.sample_rate)
        if length not in self.weighting_cache:
            self.weighting_cache[length] = weightings_at(length, self.sample_rate)
        return self.weighting_cache[length]

    def _accumulate(self, rows, kept):
        """Add weighted samples ``kept`` of ``rows`` to the VDV's and crest factor's sums."""
        square = kept * kept
        self.weighted_square_sum[rows] += np.sum(square, axis=1)
        self.weighted_fourth_sum[rows] += fourth_power_sum(kept, square, overwrite=True)
        self.weighted_peak[rows] = np.maximum(self.weighted_peak[rows], peak_magnitude(kept))

    def _weigh(self, ready, block=None, recurring=False):
        """Weight the next ``ready`` samples of ``pending`` followed by ``block`` and keep what
        later ones need.

        The FFT runs over them extended by their last value to a length of factors 2, 3 and
        5 (:func:`fast_length`; a length with a large prime factor costs pocketfft up to
        three times as much): the extension lies beyond the lookahead, as the record's
        continuation would, and what it changes in the kept samples is the weighting's tail
        the lookahead already bounds. Each chunk of rows is written once, into one extended
        array that the chunks share (a joined copy and a padded one cost a tenth of a
        streamed record's statistics). ``recurring``: at a block's start, whose length
        recurs (:meth:`weightings`), and where nothing is kept: :meth:`add` keeps the
        block's end."""
        held = self.pending.shape[1]
        samples = held + (0 if block is None else block.shape[1])
        length = fast_length(samples)
        response = self.weightings(length, recurring)[0]
        systems = self.pending.shape[0]
        chunks = row_chunks(systems)
        buffer = np.empty((min(systems, chunks[0].stop), length))
        following = None if recurring else np.empty((systems, samples - ready))
        for rows in chunks:  # each row's own values
            extended = buffer[:min(rows.stop, systems) - rows.start]
            extended[:, :held] = self.pending[rows]
            if block is not None:
                extended[:, held:samples] = block[rows]
            extended[:, samples:] = extended[:, samples - 1:samples]  # the last value, held
            weighted = history_from_spectrum(np.fft.rfft(extended, axis=-1), response, length,
                                             overwrite=True)
            self._accumulate(rows, weighted[:, self.memory:self.memory + ready])
            if following is not None:
                following[rows] = extended[:, ready:samples]
        self.pending = following

    def finish(self):
        """The responses of the whole record, as :func:`seat_statistics` returns them."""
        ready = self.pending.shape[1] - self.memory
        if ready > 0:
            self._weigh(ready)
        count = self.count
        with np.errstate(invalid="ignore"):  # no motion: peak / RMS is 0 / 0, NaN
            crest = self.weighted_peak / np.sqrt(self.weighted_square_sum / count)
        return {
            "aw_seat": np.sqrt(self.paper_sum / self.periodogram_count),
            "aw_seat_wk": np.sqrt(self.wk_sum / self.periodogram_count),
            "seat_rms": np.sqrt(self.square_sum / count),
            "vdv": (self.weighted_fourth_sum / self.sample_rate) ** 0.25,  # clause 6.3.2
            "crest_factor": crest,  # clause 6.2.1
        }

"""The time method's long records, integrated and evaluated block by block (issue 13: memory
bounded by a block, not the duration).

Sources: the kernel called once over all the steps (chunks must give its bits); the
responses of the whole record computed in the test (the streamed ones differ only through
the edges of the blocks, a bound stated below); the exact frequency-domain solution of the
same linear model, with the statistical error of one realisation derived from its spectrum.
"""

import tracemalloc

import numpy as np
import pytest

from ridecli import comfort, seat_stream
from ridecli.responses import road_profiles
from ridecli.road import OrnsteinUhlenbeckRoad, RoadSpectrum
from ridecli.solvers import blocks, frequency
from ridecli.solvers import time as time_solver
from ridecli.solvers.batch import build_batch
from tests.validation.test_kernel_lanes import _designs

RATE = 1000.0  # [Hz], the default time step of 1 ms


def _simulate(vehicles, settings, road, damping="nonlinear", **options):
    batch = build_batch(vehicles, [60 / 3.6], damping)
    profiles = road_profiles(road, time_solver.required_length(batch, settings), 0.01, 3, 1)
    result = time_solver.simulate(batch, profiles, 0.01, np.zeros(batch.size, int), settings,
                                  **options)
    return batch, result


class _Blocks:
    """Stands in for seat_stream.SeatStream: keeps the blocks the solver hands over."""

    lengths = []  # of the blocks of every instance
    lasts = []  # whether each was given as the record's last

    def __init__(self, systems, sample_rate):
        self.blocks = []

    def add(self, block, periodogram=None, last=False):
        self.blocks.append(block.copy())
        self.lengths.append(block.shape[1])
        self.lasts.append(last)

    def finish(self):
        return {"record": np.concatenate(self.blocks, axis=1)}


def test_blocks_give_the_bits_of_one_call(truck, monkeypatch):
    """A record cut into three kernel calls (a block of 700 samples here) equals one call's,
    bit for bit: the seat acceleration, the monitors' sums and the lift-off counts. A very
    rough road (class E) makes the tyres leave the road, so that the counts are not zeros;
    9 designs fill a vector group and a padded one."""
    rough = OrnsteinUhlenbeckRoad(RoadSpectrum(4096e-6))
    settings = time_solver.TimeSettings(3.0, 1.0, 1e-3)  # 2000 recorded samples
    designs = _designs(truck, 9)
    _, whole = _simulate(designs, settings, rough, records=True)
    monkeypatch.setattr(blocks, "BLOCK", 700)
    monkeypatch.setattr(blocks, "BLOCK_OVERLAPS", 0)  # blocks shorter than the overlap
    monkeypatch.setattr(time_solver, "SeatStream", _Blocks)
    _, blocked = _simulate(designs, settings, rough)
    assert "acceleration" not in blocked
    assert _Blocks.lengths == [700, 700, 600]
    assert _Blocks.lasts == [False, False, True]
    assert np.array_equal(blocked["seat"]["record"], whole["acceleration"])
    for key in ("monitor_mean", "monitor_rms", "lift_off"):
        assert np.array_equal(blocked[key], whole[key]), key
    assert np.all(whole["lift_off"] > 0.0)


def test_records_up_to_a_block_are_kept_whole():
    """The default 55 s record (and every committed result) is evaluated as a whole record,
    as before the streaming existed, at any sample rate (a block is at least three Wk
    overlaps: 122 880 samples at 2 kHz); a longer one streams, and holds the whole record
    only when its record or histories are asked for."""
    assert not time_solver.streams(55_000, 1000.0)
    assert not time_solver.streams(time_solver.BLOCK, 1000.0)
    assert time_solver.streams(time_solver.BLOCK + 1, 1000.0)
    assert not time_solver.streams(110_000, 2000.0)
    assert time_solver.streams(122_881, 2000.0)
    assert time_solver.held_samples(10**6, 1000.0, histories=True) == 10**6
    assert time_solver.held_samples(10**6, 1000.0, records=True) == 10**6
    assert time_solver.held_samples(70_000, 1000.0) == 70_000  # never more than the record


def _weighted_at_rest(record):
    """The Wk-weighted history of ``record`` (B, n) by one FFT over it held at its first and
    last values for 49.152 s on either side (six times WK_MEMORY, so that the reference does
    not share the stream's truncation): the filter at rest on the first sample, as SeatStream
    defines it, computed in one piece instead of block by block."""
    pad = int(49.152 * RATE)
    padded = np.concatenate((np.repeat(record[:, :1], pad, axis=1), record,
                             np.repeat(record[:, -1:], pad, axis=1)), axis=1)
    return comfort.weighted_history(padded, RATE, "wk")[:, pad:pad + record.shape[1]]


def _stream(record, blocks):
    """SeatStream's responses of ``record`` given in ``blocks`` nearly equal blocks."""
    stream = seat_stream.SeatStream(record.shape[0], RATE)
    for block in np.array_split(record, blocks, axis=1):
        stream.add(block)
    return stream.finish()


@pytest.mark.slow
def test_streamed_responses_match_the_whole_record(truck, class_c_road):
    """A 190 s record of 8 designs (three blocks) evaluated by SeatStream against the
    responses of the whole record computed here.

    - aw (both weightings) against comfort.seat_statistics' periodogram of the whole record:
      the two estimates differ only in terms within the weightings' memory of an edge (the
      whole record's circular wrap, each block's edges in Welch's mean); both weightings
      forget in about tau = 1 s (the 0.4 Hz high-pass of Wk and the paper weighting's 0.5 Hz
      edge: time constant 1 / (2 pi 0.4 / sqrt 2) = 0.56 s), and 4 edges in 190 s give a
      relative difference of at most 4 tau / T = 2.1 %.
    - VDV and crest factor against the weighted history of the record held at rest
      (_weighted_at_rest): the same linear filter, so only the Wk response's tail beyond the
      overlaps separates them (stated in comfort.WK_MEMORY: 1e-5 of the weighted RMS). Not
      against seat_statistics' history: its FFT joins the record's end to its start, and the
      jump (here 5 m/s^2) puts a spurious peak near its start (asserted below).
    - seat RMS: the same sum of squares, so only rounding (1e-12)."""
    settings = time_solver.TimeSettings(195.0, 5.0, 1e-3)
    _, result = _simulate(_designs(truck, 8), settings, class_c_road, records=True)
    record = result["acceleration"]
    whole = comfort.seat_statistics(record, RATE)
    streamed = _stream(record, 3)
    for key in ("aw_seat", "aw_seat_wk"):
        assert np.allclose(streamed[key], whole[key], rtol=4 * 1.0 / 190.0, atol=0.0), key
    weighted = _weighted_at_rest(record)
    assert np.allclose(streamed["vdv"], comfort.vibration_dose_value(weighted, RATE),
                       rtol=1e-5, atol=0.0)
    assert np.allclose(streamed["crest_factor"], comfort.crest_factor(weighted), rtol=1e-5,
                       atol=0.0)
    assert np.allclose(streamed["seat_rms"], whole["seat_rms"], rtol=1e-12, atol=0.0)
    assert np.all(whole["crest_factor"] > 1.2 * streamed["crest_factor"])  # the seam's peak


def test_wk_overlap_leaves_the_weighted_history_exact():
    """White noise of 40 s in 8 blocks of 5 000 samples (shorter than the overlaps, so that
    the pending samples span several blocks): VDV and crest factor equal those of the one
    FFT of _weighted_at_rest to the 1e-5 stated for the overlaps' truncation."""
    record = np.random.default_rng(2).standard_normal((2, 40_000))
    streamed = _stream(record, 8)
    weighted = _weighted_at_rest(record)
    assert np.allclose(streamed["vdv"], comfort.vibration_dose_value(weighted, RATE),
                       rtol=1e-5, atol=0.0)
    assert np.allclose(streamed["crest_factor"], comfort.crest_factor(weighted), rtol=1e-5,
                       atol=0.0)



def test_periodogram_ffts_weighting_leaves_the_weighted_history_exact():
    """White noise of 100 s in blocks longer than the overlaps (the middle of each weighted
    from its periodograms' FFT), the last one's periodograms over 28 800 of its 29 000
    samples: VDV and crest factor equal those of the one FFT of _weighted_at_rest to the
    1e-5 stated for the overlaps' truncation; white noise has more of its power near the
    Nyquist frequency, where the response's 1/k tail comes from, than a seat record."""
    record = np.random.default_rng(4).standard_normal((2, 100_000))
    stream = seat_stream.SeatStream(record.shape[0], RATE)
    for first, last, used in ((0, 40_000, 40_000), (40_000, 71_000, 31_000),
                              (71_000, 100_000, 28_800)):
        stream.add(np.ascontiguousarray(record[:, first:last]), used)
    streamed = stream.finish()
    weighted = _weighted_at_rest(record)
    assert np.allclose(streamed["vdv"], comfort.vibration_dose_value(weighted, RATE),
                       rtol=1e-5, atol=0.0)
    assert np.allclose(streamed["crest_factor"], comfort.crest_factor(weighted), rtol=1e-5,
                       atol=0.0)

def _exact_aw_and_error(truck, road, record_seconds):
    """The frequency method's aw (paper weighting) of the linear model at 60 km/h and the
    standard error of one realisation's estimate over ``record_seconds``: for a Gaussian
    response the mean square over T has variance (1/T) integral G_w(f)^2 df, G_w the
    one-sided weighted PSD (Bendat and Piersol, Random Data, eq. 8.115)."""
    batch = build_batch([truck], [60 / 3.6], "equivalent")
    nodes, weights = frequency.batch_quadrature(batch)
    solution = frequency.solve(batch, road, nodes=(nodes, weights))
    weighted_psd = (np.abs(solution.occupant_acceleration[0]) ** 2 * solution.road_psd[0]
                    * comfort.paper_weighting(nodes) ** 2)
    mean_square = np.sum(weighted_psd * weights)
    variance = np.sum(weighted_psd**2 * weights) / record_seconds
    return np.sqrt(mean_square), 0.5 * np.sqrt(variance) / mean_square


@pytest.mark.slow
def test_streamed_aw_of_a_long_drive_matches_the_frequency_method(truck, class_c_road):
    """One realisation of 900 s (14 blocks) of the linear model (equivalent dampers),
    streamed, against the exact frequency-domain aw. Tolerance: 4 standard errors of the
    realisation (derived from the exact spectrum) plus 0.5 % for the time method's own bias
    (the road's linear interpolation at 1 cm costs at most 0.35 %, test_time_domain)."""
    settings = time_solver.TimeSettings(905.0, 5.0, 1e-3)
    _, result = _simulate([truck], settings, class_c_road, damping="equivalent")
    assert "acceleration" not in result  # streamed
    exact, relative_error = _exact_aw_and_error(truck, class_c_road, 900.0)
    assert relative_error < 0.03  # the check means something: a few percent at most
    tolerance = 4 * relative_error + 0.005
    assert result["seat"]["aw_seat"][0] == pytest.approx(exact, rel=tolerance)


def _peak_bytes(truck, road, duration):
    """tracemalloc's peak of one design's simulation and responses, profiles excluded."""
    settings = time_solver.TimeSettings(duration, 5.0, 1e-3)
    batch = build_batch([truck], [60 / 3.6], "nonlinear")
    profiles = road_profiles(road, time_solver.required_length(batch, settings), 0.01, 3, 1)
    tracemalloc.start()
    try:
        time_solver.responses(batch, time_solver.simulate(
            batch, profiles, 0.01, np.zeros(1, int), settings))
        return tracemalloc.get_traced_memory()[1]
    finally:
        tracemalloc.stop()


@pytest.mark.slow
def test_memory_does_not_grow_with_the_duration(truck, class_c_road):
    """Peak memory of a 600 s drive within 1.25 times that of a 150 s one (both streamed): it
    would be 4 times if it grew with the duration; the 25 % is the last block's length (the
    blocks' lengths differ with the duration) and Python's own allocations."""
    short = _peak_bytes(truck, class_c_road, 155.0)
    long = _peak_bytes(truck, class_c_road, 605.0)
    assert long < 1.25 * short, (short, long)

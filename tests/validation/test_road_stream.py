"""The OU road streamed into the time kernel window by window (issue 13: a long drive without
histories in memory that does not grow with its length).

Sources: the profiles drawn whole by ``responses.road_profiles`` (every window must be their
samples, bit for bit); the OU recursion in Python floats (the compiled one's bits); the time method
run over the whole profiles (every response of the streamed run equal, ``np.array_equal``).
"""

import numpy as np
import pytest

from ridecli import budget, responses, road_stream
from ridecli import road as road_module
from ridecli.responses import RunSettings, road_profiles
from ridecli.road import OrnsteinUhlenbeckRoad, RoadSpectrum, SpectralRoad
from ridecli.road_stream import ProfileStream
from ridecli.solvers import blocks
from ridecli.solvers import time as time_solver
from ridecli.solvers.batch import build_batch
from tests.validation.test_kernel_lanes import _designs

DX = 0.01  # [m]


@pytest.fixture
def small_pieces(monkeypatch):
    """Pieces of 1000 samples (10 m), so that short runs cross many of them."""
    monkeypatch.setattr(road_module, "GENERATION_PIECE", 1000)


def test_the_compiled_recursion_has_the_recursions_bits():
    """Against y_k = x_k + rho y_(k-1) in Python floats (IEEE double, one rounding per
    operation, lfilter's order: tests/validation/test_road checks lfilter against it)."""
    from ridecli.solvers.recursion import first_order_recursion

    x = np.random.default_rng(4).standard_normal(5000)
    rho = float(np.exp(-2.0 * np.pi * 0.011 * DX))
    expected = [float(x[0])]
    for value in x[1:]:
        expected.append(float(value) + rho * expected[-1])
    assert np.array_equal(first_order_recursion(x, rho), np.array(expected))


def test_windows_are_the_whole_profiles_samples(class_c_road, small_pieces):
    """Windows that move forward, overlap, skip whole pieces and reach the end, of three
    realisations, against the profiles drawn whole with the same seed."""
    whole = road_profiles(class_c_road, 123.456, DX, 7, 3)
    windows = ProfileStream(class_c_road, 123.456, DX, 7, 3).windows()
    for near, far in ((0.0, 3.0), (2.0, 25.0), (24.5, 31.0), (80.0, 95.0), (100.0, 200.0)):
        offset, window = windows.covering(near, far)
        assert offset <= near / DX and offset + window.shape[1] >= min(far / DX + 2,
                                                                       whole.shape[1])
        assert window.flags.c_contiguous
        assert np.array_equal(window, whole[:, offset:offset + window.shape[1]]), (near, far)
    assert offset + window.shape[1] == whole.shape[1]  # clipped at the end
    with pytest.raises(ValueError, match="before the held"):
        windows.covering(10.0, 20.0)


def test_a_pass_holds_a_window_not_the_road(class_c_road):
    """An hour's road at 60 km/h (6e6 samples) crossed in the time solver's windows: the
    samples held never exceed ProfileStream.held_samples of the window's span, 4 % of the
    road here (only the windows are drawn and checked, no simulation)."""
    stream = ProfileStream(class_c_road, 60_010.0, DX, 0, 1)
    windows = stream.windows()
    span = 1100.0  # [m]: one block of 65.5 s at 16.7 m/s and a wheelbase
    bound = stream.held_samples(span)
    assert bound < 0.05 * stream.samples
    for near in np.arange(0.0, 60_010.0 - span, 1000.0):
        windows.covering(near, near + span)
        assert windows.held.shape[1] <= bound


def _run(vehicles, speeds, profiles, road_of, settings):
    batch = build_batch(vehicles, speeds, "nonlinear")
    return time_solver.simulate(batch, profiles, DX, road_of, settings)


def _assert_same_results(streamed, whole):
    assert streamed.keys() == whole.keys()
    for key, value in whole.items():
        if key == "seat":
            for name in value:
                assert np.array_equal(streamed[key][name], value[name]), name
        elif isinstance(value, np.ndarray):
            assert np.array_equal(streamed[key], value), key
        else:
            assert streamed[key] == value, key


def test_a_streamed_road_gives_the_whole_roads_bits(truck, small_pieces, monkeypatch):
    """9 designs (a vector group and a padded one) at two speeds on two realisations, the
    record cut into blocks of about 700 samples and the road drawn in pieces of 10 m: every
    response equal to the run over the profiles drawn whole, bit for bit; each kernel call
    got a window within profile_span (not the road), further along the road call by call."""
    rough = OrnsteinUhlenbeckRoad(RoadSpectrum(4096e-6))  # class E: the tyres lift off
    settings = time_solver.TimeSettings(6.0, 1.0, 1e-3)
    speeds = np.array([60.0, 70.0]) / 3.6
    vehicles = _designs(truck, 9)
    road_of = np.arange(len(vehicles) * speeds.size) % 2
    batch = build_batch(vehicles, speeds, "nonlinear")
    length = time_solver.required_length(batch, settings)
    whole = _run(vehicles, speeds, road_profiles(rough, length, DX, 11, 2), road_of, settings)
    monkeypatch.setattr(blocks, "BLOCK", 700)
    monkeypatch.setattr(blocks, "BLOCK_OVERLAPS", 0)
    blocked = _run(vehicles, speeds, road_profiles(rough, length, DX, 11, 2), road_of,
                   settings)
    calls = []
    covering = road_stream.ProfileWindows.covering

    def spy(self, near, far):
        offset, window = covering(self, near, far)
        calls.append((offset, window.shape[1]))
        return offset, window

    monkeypatch.setattr(road_stream.ProfileWindows, "covering", spy)
    streamed = _run(vehicles, speeds, ProfileStream(rough, length, DX, 11, 2), road_of,
                    settings)
    assert "seat" in streamed and np.all(streamed["lift_off"] > 0.0)
    _assert_same_results(streamed, blocked)  # the same blocks, the road whole
    for key in ("monitor_mean", "monitor_rms", "lift_off"):  # and the kernel's one call
        assert np.array_equal(streamed[key], whole[key]), key
    offsets = [offset for offset, _ in calls]
    assert len(calls) > 3 and offsets == sorted(offsets) and offsets[-1] > 0
    span = time_solver.profile_span(batch, settings)  # the blocks of 700 samples
    assert max(size for _, size in calls) <= span / DX + 2 * road_stream.WINDOW_MARGIN + 3
    assert span / DX < 0.7 * (length / DX)


def _settings(duration):
    return RunSettings(np.array([60.0]) / 3.6, duration, 1.0, 1e-3, 5, 2, "time", "nonlinear")


def test_evaluate_streams_an_ou_road_only(truck, class_c_road, monkeypatch):
    """``evaluate`` of a record longer than a block (700 samples here) hands the kernel a
    ProfileStream of an OU road, with the values of the profiles of ``time_profiles`` passed
    whole, and so does ``frozen_profiles`` (the studies' common roads); the spectral road
    (one inverse FFT) and a kept record (histories) get the whole profiles."""
    monkeypatch.setattr(blocks, "BLOCK", 700)
    monkeypatch.setattr(blocks, "BLOCK_OVERLAPS", 0)
    handed = []
    simulate = time_solver.simulate

    def spy(batch, profiles, *arguments, **options):
        handed.append(type(profiles))
        return simulate(batch, profiles, *arguments, **options)

    monkeypatch.setattr(time_solver, "simulate", spy)
    settings = _settings(3.0)
    whole = responses.evaluate([truck], class_c_road, settings, profiles=responses
                               .time_profiles([truck], class_c_road, settings))
    streamed = responses.evaluate([truck], class_c_road, settings)
    assert handed == [np.ndarray, ProfileStream]
    for key in whole.keys:
        assert np.array_equal(streamed.mean(key), whole.mean(key)), key
    frozen = responses.frozen_profiles([truck], class_c_road, settings)  # the studies'
    assert isinstance(frozen, ProfileStream)
    again = responses.evaluate([truck], class_c_road, settings, profiles=frozen)
    for key in whole.keys:
        assert np.array_equal(again.mean(key), whole.mean(key)), key
    assert isinstance(responses.frozen_profiles([truck], class_c_road, _settings(1.5)),
                      np.ndarray)  # a record of one block: drawn whole
    handed.clear()
    responses.evaluate([truck], SpectralRoad(RoadSpectrum(256e-6)), settings)
    responses.evaluate([truck], class_c_road, settings, histories=True)
    assert handed == [np.ndarray, np.ndarray]


def test_the_memory_estimate_counts_a_window_of_a_streamed_road(truck, class_c_road,
                                                               monkeypatch):
    """An hour's drive at 60 km/h under a 200 MB budget: the road whole is 2 x 48 MB, and 13
    systems fit one call beside it (test_stream_budget); streamed, the estimate counts the
    window of the transient and a block (1.1 km) and the pieces drawn, 4 % of the road, so
    that 26 fit."""
    settings = RunSettings(np.array([60.0]) / 3.6, 3600.0, 1.0, 1e-3, 5, 1, "time",
                           "nonlinear")
    stream = ProfileStream(class_c_road, 60_030.0, DX, 5, 1)
    batch = build_batch([truck], settings.speeds, "nonlinear")
    span = time_solver.profile_span(batch, settings.time_settings)
    assert span == pytest.approx(np.max(batch.road_x[:, 0] - batch.road_x[:, -1])
                                 + 60 / 3.6 * (1.0 + 65.536), rel=1e-12)
    held = stream.held_samples(span)
    assert held < 0.05 * stream.samples
    monkeypatch.setattr(budget, "memory_budget", lambda: 200e6)
    record = time_solver.held_samples(3_599_000, 1000.0) * time_solver.BYTES_PER_SAMPLE
    assert responses.time_chunk(1, settings.time_settings, None, class_c_road, [truck],
                                settings, DX, None) == 13
    chunk = responses.time_chunk(1, settings.time_settings, stream, class_c_road, [truck],
                                 settings, DX, None)
    assert chunk == int((200e6 - 16.0 * held) // record) == 26


def _traced_peak(truck, road, duration):
    """tracemalloc's peak of one design's evaluation, its road drawn inside it [bytes]."""
    import tracemalloc

    settings = RunSettings(np.array([60.0]) / 3.6, duration, 5.0, 1e-3, 3, 1, "time",
                           "nonlinear")
    tracemalloc.start()
    try:
        responses.evaluate([truck], road, settings)
        return tracemalloc.get_traced_memory()[1]
    finally:
        tracemalloc.stop()


@pytest.mark.slow
def test_a_long_drive_with_its_road_does_not_grow(truck, class_c_road):
    """Peak memory of a 905 s drive, road included, within 1.1 times that of a 184.104 s one
    (both streamed, their records 13 and 2 blocks of 2^16 samples and the same last block of
    48 032, whose length sets what the last block's weighting holds: 7.2 to 10.9 MB from 155 to
    200 s, measured): drawn whole, the road alone would add 8 bytes per 1 cm, 12 MB over 905 s,
    above the short drive's whole peak; the 10 % is Python's own allocations (the long drive
    measured 0.96 times the short)."""
    _traced_peak(truck, class_c_road, 184.104)  # imports and the kernel loaded, untraced next
    short = _traced_peak(truck, class_c_road, 184.104)
    long = _traced_peak(truck, class_c_road, 905.0)
    assert long < 1.1 * short, (short, long)
    assert 8.0 * 900 * 60 / 3.6 / DX > 0.5 * short  # the whole road would show


def test_whole_profiles_are_converted_as_the_kernel_takes_them(truck, class_c_road):
    """Read-only float32 profiles drawn whole give the bits of their float64 copy (each
    kernel call converts them as the first one did)."""
    settings = time_solver.TimeSettings(2.0, 1.0, 1e-3)
    batch = build_batch([truck], [60 / 3.6], "nonlinear")
    single = road_profiles(class_c_road, time_solver.required_length(batch, settings), DX, 2,
                           1).astype(np.float32)
    single.setflags(write=False)
    found = time_solver.simulate(batch, single, DX, np.zeros(1, int), settings)
    expected = time_solver.simulate(batch, single.astype(np.float64), DX, np.zeros(1, int),
                                    settings)
    _assert_same_results(found, expected)


@pytest.mark.parametrize("limit", [10**9, 1000])  # Python recursion; lfilter, as if long
def test_the_time_methods_whole_profiles_have_the_python_recursions_bits(truck, class_c_road,
                                                                         small_pieces,
                                                                         monkeypatch, limit):
    """time_profiles(compiled=True) draws an OU road's whole profiles with the compiled
    recursion; they are the profiles of the Python recursion (and of lfilter, which a profile
    above PYTHON_RECURSION_LIMIT uses: the limit lowered here) to the bit, over many pieces."""
    from ridecli.road_realisations import time_profiles

    monkeypatch.setattr(road_module, "PYTHON_RECURSION_LIMIT", limit)
    settings = _settings(4.0)  # two realisations
    compiled = time_profiles([truck], class_c_road, settings, DX, compiled=True)
    plain = time_profiles([truck], class_c_road, settings, DX)
    assert compiled.shape == plain.shape and compiled.shape[1] > 5 * 1000  # many pieces
    assert np.array_equal(compiled, plain)

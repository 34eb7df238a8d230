"""Peak memory against simulated duration, in ``python -m ridecli.bench`` (``--only
scaling``; issue 13: a 1 h drive must not need memory proportional to it unless histories are
saved).

One design (``ride simulate``'s defaults: the truck at 60 km/h on one class C road, time
method, no histories kept), through the Python API, in a new interpreter per duration. The
figure is the growth of the interpreter's peak resident set over the simulation: its peak
after a 1 s drive (the imports done and the compiled kernel loaded) is subtracted. The peak is
``VmHWM`` of Linux's ``/proc/self/status``, the peak of this process image alone
(``ru_maxrss`` also keeps the resident set of the process it was forked from, here this
benchmark's hundreds of MB, which hid the growth). One unmeasured child runs
first, so that no measured one compiles (whose memory would raise its baseline). The memory
is bounded when its growth from the second longest to the longest drive stays below
:data:`BOUNDED_BELOW` per simulated second.
"""

from __future__ import annotations

import subprocess
import sys

from ridecli.bench_common import child_environment

#: Simulated durations [s], the longest the run config allows (3600 s) last.
DURATIONS = (60.0, 600.0, 3600.0)

#: Growth per simulated second [bytes/s] under which the memory counts as bounded: 1 kB/s,
#: 3 MB over the last 50 minutes of the hour, about 1 % of the 80-115 kB/s of the kernel that
#: keeps the whole occupant's acceleration (issue 13).
BOUNDED_BELOW = 1e3

#: The children's measure: this process image's peak resident set [KiB].
_PEAK = """
import pathlib, sys

def status(field="VmHWM"):
    return next(int(line.split()[1]) for line in
                pathlib.Path("/proc/self/status").read_text().splitlines()
                if line.startswith(field + ":"))

peak = status
"""

#: The child of the figure: its peak after a short drive, then after the measured one.
_CHILD = _PEAK + """
from ridecli import api
api.simulate(duration=1.0, transient=0.5)
baseline = peak()
api.simulate(duration=float(sys.argv[1]), histories=False)
print(baseline, peak())
"""

#: The child of its parts: the road's profile drawn whole (as ``ride road`` and a run keeping
#: its histories hold it), then let go, the peak reset to the resident set (Linux's
#: clear_refs 5) and the design simulated over the same road streamed
#: (:class:`ridecli.road_stream.ProfileStream`, as a run without histories draws it) and its
#: responses computed (the functions the solvers' section times), so that the whole road's
#: memory freed does not hide the simulation's growth.
_PARTS_CHILD = _PEAK + """
from ridecli.bench_common import BatchCase, default_case
from ridecli.road_stream import ProfileStream
from ridecli.solvers.time import required_length
vehicle, road, dx = default_case()
BatchCase(vehicle, 1, road, dx, 1.0, 0.5).evaluate()
baseline = peak()
case = BatchCase(vehicle, 1, road, dx, float(sys.argv[1]))
drawn = peak()
case.profiles = ProfileStream(road, required_length(case.batch, case.settings), dx, 0, 1)
pathlib.Path("/proc/self/clear_refs").write_text("5")
resident = status("VmRSS")
case.evaluate()
print(baseline, drawn, resident, peak())
"""


def _child_peaks(program, duration, count):
    """The ``count`` sizes [KiB] a child running ``program`` for a drive of ``duration`` [s]
    prints last."""
    run = subprocess.run([sys.executable, "-c", program, str(duration)], capture_output=True,
                         text=True, env=child_environment(), check=False)
    if run.returncode != 0:
        raise SystemExit(f"the memory figure's child ({duration:g} s) failed: "
                         f"{run.stderr[-400:]}")
    return [int(word) for word in run.stdout.split()[-count:]]


def peak_growth(duration):
    """Growth of a new interpreter's peak resident set over one design's drive of
    ``duration`` [s] by the Python API, in bytes."""
    baseline, peak = _child_peaks(_CHILD, duration, 2)
    return (peak - baseline) * 1024.0  # VmHWM counts kibibytes


def part_growths(duration):
    """Growth of a new interpreter's peak resident set [bytes] while the road profile of a
    drive of ``duration`` [s] is drawn whole, and then while one design is simulated over the
    same road streamed and its responses computed."""
    baseline, drawn, resident, peak = _child_peaks(_PARTS_CHILD, duration, 4)
    return (drawn - baseline) * 1024.0, (peak - resident) * 1024.0


def growth_rate(durations, peaks):
    """Growth per simulated second between the two longest drives [bytes/s]; ``durations``
    [s] ascending, ``peaks`` [bytes]."""
    return (peaks[-1] - peaks[-2]) / (durations[-1] - durations[-2])


def run():
    """Measure and print the peak memory against duration; returns the figures."""
    peak_growth(6.0)  # the caches warm (a kernel compiled here would be measured)
    peaks = [peak_growth(duration) for duration in DURATIONS]
    parts = [part_growths(duration) for duration in DURATIONS]
    rate = growth_rate(DURATIONS, peaks)
    print("peak memory of one design against duration (ride simulate's defaults, no "
          "histories; growth of the peak resident set, VmHWM, in a new interpreter): "
          + ", ".join(f"{d:g} s: {p / 1e6:.1f} MB" for d, p in zip(DURATIONS, peaks,
                                                                    strict=True))
          + f"; {rate / 1e3:.1f} kB per simulated second from {DURATIONS[-2]:g} to "
          f"{DURATIONS[-1]:g} s. Its parts, in another interpreter: drawing the whole road "
          "(ride road, histories) " + ", ".join(f"{road / 1e6:.1f}" for road, _ in parts)
          + " MB, then simulating over the road streamed and the responses "
          + ", ".join(f"{rest / 1e6:.1f}" for _, rest in parts) + " MB")
    return {"peak_bytes": dict(zip(DURATIONS, peaks, strict=True)), "peak_growth_rate": rate,
            "peak_road_bytes": dict(zip(DURATIONS, (road for road, _ in parts), strict=True)),
            "peak_simulation_bytes": dict(zip(DURATIONS, (rest for _, rest in parts),
                                              strict=True))}

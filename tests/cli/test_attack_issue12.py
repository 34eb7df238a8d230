"""Reproducers found by attacking issue 12 (modes, frf, events, histories, damper data).

Each test asserts the behaviour the issue, the README or the project's standards promise; each
FAILS on the code as merged at 9feac91 (a report of defects, not yet fixed).
"""

import json

import numpy as np
import pytest

from tests.conftest import ride


def _assert_clean_refusal(done, names):
    """Exit 1, one ``error:`` line naming ``names``, no traceback."""
    assert "Traceback" not in done.stderr, done.stderr[-2000:]
    assert done.returncode == 1, (done.returncode, done.stderr[-500:])
    assert names in done.stderr, done.stderr


@pytest.mark.parametrize("damping", ["equivalent", "nonlinear"])
def test_frf_refuses_an_event_road_without_a_traceback(damping):
    # ride frf needs a stationary road's PSD; an event road has none. modes and simulate
    # --method frequency refuse it in one line; frf raised AttributeError ('EventRoad' object
    # has no attribute 'psd') through the whole CLI.
    done = ride("frf", "--road", "configs/road-bump.yaml", "--damping", damping,
                "--frequencies", "0.5:20:10")
    _assert_clean_refusal(done, "configs/road-bump.yaml")


def test_modes_refusing_an_event_road_names_the_file():
    # The standards: one line naming the file and the field path. It said "error: road:
    # [method] ..." without the file the user gave.
    done = ride("modes", "--vehicle", "configs/quarter-car.yaml", "--damping", "nonlinear",
                "--road", "configs/road-bump.yaml")
    _assert_clean_refusal(done, "configs/road-bump.yaml")


def test_an_event_longer_than_the_run_is_not_told_to_start_before_the_road():
    # A 2 km bump in a 10 s run at 60 km/h: the message proposed "a start of at most -1833 m",
    # a negative start, which is itself refused (it would lie in the transient). It should say
    # the event is too long for the run (or ask for a longer run.duration only).
    done = ride("simulate", "--vehicle", "configs/quarter-car.yaml", "--road",
                "configs/road-bump.yaml", "--speeds", "60", "--duration", "10",
                "--set", "road.event.length=2000")
    _assert_clean_refusal(done, "road.event.length=2000")
    assert "at most -" not in done.stderr, done.stderr


def _quarter_car_over_short_bump(speed_kmh, height, length, start):
    """Reference: the quarter car (configs/quarter-car.yaml, eq. 5 damper with its bleed
    region, linear tyre) over a half-sine bump by scipy's solve_ivp with steps resolving the
    bump (an independent second method); peak suspension travel [mm] and peak seat (body)
    acceleration [m/s^2]."""
    from scipy.integrate import solve_ivp

    body, wheel, spring, tyre = 2000.0, 303.5, 205000.0, 900000.0
    c1, c2, c3 = 18.27, 1.487, 0.5996

    def damper(rate):
        speed = abs(rate) * 1000.0  # mm/s, v_bleed 1 mm/s
        profile = speed ** c3 if speed >= 1.0 else speed
        return c1 * (1.0 + c2 * np.sign(rate)) * profile

    velocity = speed_kmh / 3.6

    def road(time):
        x = velocity * time - start
        return height * np.sin(np.pi * x / length) if 0.0 <= x <= length else 0.0

    def derivative(time, state):
        z_body, z_wheel, v_body, v_wheel = state
        link = spring * (z_body - z_wheel) + damper(v_body - v_wheel)
        contact = tyre * (z_wheel - road(time))
        return [v_body, v_wheel, -link / body, (link - contact) / wheel]

    meet, cross = start / velocity, length / velocity
    over = solve_ivp(derivative, (meet - 0.05, meet + cross), [0.0] * 4,
                     max_step=cross / 400, rtol=1e-9, atol=1e-12)
    after = solve_ivp(derivative, (meet + cross, meet + 2.0), over.y[:, -1], max_step=1e-3,
                      rtol=1e-9, atol=1e-12)
    states = np.concatenate([over.y, after.y], axis=1)
    times = np.concatenate([over.t, after.t])
    acceleration = [derivative(t, y)[2] for t, y in zip(times, states.T, strict=True)]
    return 1000.0 * np.max(np.abs(states[0] - states[1])), np.max(np.abs(acceleration))


@pytest.mark.slow
def test_a_short_bump_at_speed_is_resolved_or_refused():
    # A 2 cm long, 5 cm high half-sine bump (a cleat) at 120 km/h: the vehicle crosses it in
    # 0.6 ms, less than one 1 ms RK4 step (33 mm of road per step). ride checked only that the
    # profile spacing dx resolves the event, not the time step, and reported peak travel
    # 0.479 mm and peak seat acceleration 0.108 m/s^2 where solve_ivp gives 0.841 mm and
    # 0.168 m/s^2 (-43 %, -36 %): silently wrong. Either the run resolves the event (sub-steps,
    # or a time step fitted to it) or it is refused in one line naming run.time_step.
    # (Fixed: refused below 10 steps per event, docs/model.md; the profile is given 10 samples
    # over the bump, road.dx 2 mm, as the default 1 cm, 2 samples, is itself refused: its
    # linear interpolant cuts the crest, peaks measured 22 % low.)
    speed, height, length, start = 120.0, 0.05, 0.02, 60.0
    run = ["simulate", "--vehicle", "configs/quarter-car.yaml", "--road",
           "configs/road-bump.yaml", "--speeds", str(speed), "--duration", "4",
           "--transient", "1", "--set", f"road.event.length={length}",
           "--set", f"road.event.start={start}", "--set", "road.dx=0.002", "--json"]
    done = ride(*run)
    _assert_clean_refusal(done, "time_step")
    advised = float(done.stderr.split("a run.time_step of at most ")[1].split(" s")[0])
    done = ride(*run, "--time-step", str(advised))
    assert done.returncode == 0, done.stderr
    shock = json.loads(done.stdout)["shocks"][0]
    travel, acceleration = _quarter_car_over_short_bump(speed, height, length, start)
    # 3 %: an integration resolving the bump agrees with solve_ivp to well under 1 % (the
    # shipped 0.5 m bump at 60 km/h agrees to 0.1 %; 10 steps per event within 0.4 %, 10
    # samples over it within 0.9 %, docs/model.md); the rest is the sampling of peaks.
    assert shock["peak_travel_front"] == pytest.approx(travel, rel=0.03)
    assert shock["peak_seat_acceleration"] == pytest.approx(acceleration, rel=0.03)


def test_undamped_modes_report_no_negative_damping_ratio():
    # With suspension.front.damping=0 (and the tyre's 0) the quarter car's modes are undamped:
    # their damping ratio is 0. ride wrote -2.2e-17 for the body bounce: a negative damping
    # ratio is an unstable mode to any script that checks the sign, and rounding noise written
    # as a result.
    done = ride("modes", "--vehicle", "configs/quarter-car.yaml", "--set",
                "suspension.front.damping=0", "--json")
    assert done.returncode == 0, done.stderr
    ratios = [row["damping_ratio"] for row in json.loads(done.stdout)["rows"]]
    assert all(ratio >= 0.0 for ratio in ratios), ratios


def test_a_bench_csv_saved_by_a_spreadsheet_with_a_byte_order_mark_is_read(tmp_path):
    # Spreadsheets' "CSV UTF-8" export starts with a UTF-8 byte order mark. ride refused the
    # header as "missing velocity (header '\ufeffvelocity [mm/s],force [N]')". Exact eq. (5)
    # data must give back its parameters (a fit of exact data: residual 0).
    velocity = np.linspace(-1500.0, 1500.0, 31)
    force = 36.54 * (1.0 + 1.487 * np.sign(velocity)) * np.where(
        np.abs(velocity) < 1.0, np.abs(velocity), np.abs(velocity) ** 0.5996)
    rows = zip(velocity, force, strict=True)
    lines = ["velocity [mm/s],force [N]"] + [f"{float(v)!r},{float(f)!r}" for v, f in rows]
    bench = tmp_path / "bench.csv"
    bench.write_text("\n".join(lines) + "\n", encoding="utf-8-sig")
    done = ride("damper", "fit", bench, "--law", "power")
    assert done.returncode == 0, done.stderr
    assert "c1: 36.54" in done.stdout, done.stdout


def _bump_shocks(start):
    """The quarter car's shock record over the shipped bump met after ``start`` metres at
    60 km/h in a 10 s run (5 s transient)."""
    done = ride("simulate", "--vehicle", "configs/quarter-car.yaml", "--road",
                "configs/road-bump.yaml", "--speeds", "60", "--duration", "10",
                "--set", f"road.event.start={start}", "--json")
    return done


def test_an_event_at_the_end_of_the_run_is_refused_or_measured_in_full():
    # The check is only that the last wheel leaves the event before the run ends. Met after
    # 165 m (left at 9.93 s of 10 s) the response is cut off: MTVV 0.843 m/s^2, VDV 1.914 and
    # lift-off 0.028 s, against 1.541, 2.204 and 0.053 s for the same bump met after 100 m
    # (-45 %, -13 %, -47 %), accepted without a word. MTVV needs its 1 s window after the
    # event, and the body mode (1.45 Hz, damping ratio 0.1: time constant 1.1 s) its decay.
    # Either the run is refused (naming the start or run.duration) or measured in full.
    reference = json.loads(_bump_shocks(100).stdout)["shocks"][0]
    late = _bump_shocks(165)
    assert "Traceback" not in late.stderr, late.stderr[-2000:]
    if late.returncode == 1:
        assert "start" in late.stderr or "duration" in late.stderr, late.stderr
        return
    shock = json.loads(late.stdout)["shocks"][0]
    # 1 %: the same bump on the same flat road, only met later; a response measured in full
    # is the same to the Wk filter's leakage (docs/model.md), far below 1 %.
    for key in ("mtvv", "vdv", "lift_off_time"):
        assert shock[key] == pytest.approx(reference[key], rel=0.01), key


def test_the_shipped_bump_can_be_driven_at_highway_speed():
    # configs/road-bump.yaml puts the bump 100 m ahead, so at the default 5 s transient it is
    # refused above 72 km/h ("at 80 km/h the front wheel meets the event at 4.5 s, inside the
    # discarded transient"): `--speeds 40:100:20`, a truck's usual range, fails on the shipped
    # event. The shipped config (or a start placed from the transient) should cover the
    # speeds the other commands use, up to 100 km/h at least.
    done = ride("simulate", "--vehicle", "configs/quarter-car.yaml", "--road",
                "configs/road-bump.yaml", "--speeds", "100", "--duration", "20", "--json")
    assert done.returncode == 0, done.stderr
    assert json.loads(done.stdout)["shocks"][0]["speed_kmh"] == 100.0


def test_frf_gives_each_overlaid_design_its_own_label():
    # `ride sweep --design A --design A` labels them Design 1 and Design 2; `ride frf` gave
    # both the label 'results/optimise/best-pso.yaml', so their rows cannot be told apart
    # and config.designs (label -> document) keeps one of the two.
    done = ride("frf", "--design", "results/optimise/best-pso.yaml", "--design",
                "results/optimise/best-pso.yaml", "--frequencies", "1:2:3", "--json")
    assert done.returncode == 0, done.stderr
    document = json.loads(done.stdout)
    labels = {row["design"] for row in document["rows"]}
    assert len(labels) == 3, labels
    assert len(document["config"]["designs"]) == 2, list(document["config"]["designs"])


@pytest.mark.parametrize("length", ["50", "105.3"])
def test_ride_road_does_not_export_an_event_road_without_its_event(tmp_path, length):
    # The truck's bump starts 105.1 m into the exported profile (README). `ride road --length
    # 50` wrote a flat 50 m profile of zeros (no event at all), `--length 105.3` one cut in the
    # middle of the bump, both with exit 0: a rig would be driven on the wrong road. Either
    # the whole event is in the profile or the command is refused naming --length.
    out = tmp_path / "rig"
    done = ride("road", "--road", "configs/road-bump.yaml", "--length", length, "--out", out)
    assert "Traceback" not in done.stderr, done.stderr[-2000:]
    if done.returncode == 1:
        assert "--length" in done.stderr, done.stderr
        return
    assert done.returncode == 0, done.stderr
    profile = np.loadtxt(out / "road.csv", delimiter=",", skiprows=1)
    # The whole half sine: its 5 cm crest and the level road after it.
    assert profile[:, 1].max() == pytest.approx(0.05, rel=1e-3)
    assert profile[-1, 1] == 0.0 and profile[-1, 0] > 105.1 + 0.5


def test_a_run_whose_tyre_lifts_off_says_that_its_numbers_assume_a_pulling_tyre():
    # The linear tyre keeps pulling after lift-off (docs/model.md). Over the shipped bump the
    # quarter car's tyre leaves the road for 0.053 s (the tandem's rear tyres reach -149 kN,
    # 2.5 times their static load in tension), yet the peaks, MTVV and VDV are printed with no
    # word that they rest on a tyre holding the road. The run should say so (a note: the
    # terminal's note: lines, the JSON's notes). (Fixed: the shipped bump now lies 200 m
    # ahead, met at 12 s at 60 km/h, so the run is 15 s.)
    done = ride("simulate", "--vehicle", "configs/quarter-car.yaml", "--road",
                "configs/road-bump.yaml", "--speeds", "60", "--duration", "15", "--json")
    assert done.returncode == 0, done.stderr
    document = json.loads(done.stdout)
    assert document["shocks"][0]["lift_off"] is True
    notes = " ".join(document.get("notes", []))
    assert "lift" in notes and ("tension" in notes or "pull" in notes), document.get("notes")


def test_pareto_refuses_a_signed_mean_offset_as_an_objective():
    # `--objectives aw_seat,sws_front_mean`: the mean offset of the working space is signed
    # (extension positive) and, by the frequency method with linear dampers, identically 0;
    # ride ran the front and reported min_sws_front_mean = 0 for every design (a silent zero
    # as a result; minimising a signed offset rewards a more negative one). crest_factor, nan
    # by this method, is refused in one line; the signed, here constant, offset should be too.
    done = ride("pareto", "--vehicle", "configs/quarter-car.yaml", "--config",
                "configs/pareto-quarter-car.yaml", "--objectives", "aw_seat,sws_front_mean",
                "--budget", "20", "--population", "10")
    _assert_clean_refusal(done, "sws_front_mean")

"""``report.md`` of ``ride reproduce``: one page a vehicle engineer can read, built only from
the result files the stages wrote (so a resumed run reports the same as an uninterrupted one).
"""

from __future__ import annotations

from pathlib import Path

from ridecli.output import storage
from ridecli.studies.optimisation_results import OptimiseResult
from ridecli.studies.results import ComparisonResult, SweepResult


def _table(header, rows):
    """A markdown table."""
    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    lines += ["| " + " | ".join(str(cell) for cell in row) + " |" for row in rows]
    return "\n".join(lines)


def _number(value, digits=4):
    """A cell: ``digits`` significant digits, ``-`` when missing."""
    if value is None or value != value:
        return "-"
    return f"{value:.{digits}g}"


def _with_error(value, error, digits=4):
    text = _number(value, digits)
    return text if error is None or error != error else f"{text} ± {error:.2g}"


def _setup(config, compare):
    """Every interpretation the spec names, with its value and where it is set."""
    vehicle, road, run, optimise = (config[k] for k in ("vehicle", "road", "run", "optimise"))
    front = vehicle["suspension"]["front"].get("damper", {})
    seat = vehicle["bodies"].get("seat", {})
    stroke = compare.stroke
    algorithms = optimise["algorithms"]
    rows = [
        ("eq. (5) velocity unit", front.get("velocity_unit", "-"),
         "vehicle `suspension.*.damper.velocity_unit`"),
        ("bleed velocity of eq. (5)",
         f"{front.get('v_bleed', '-')} {front.get('velocity_unit', '')}",
         "vehicle `suspension.*.damper.v_bleed`"),
        ("seat position (l1)", f"{seat.get('x', '-')} m from the {seat.get('relative_to', 'frame')}"
         " centre", "vehicle `bodies.seat`"),
        ("static axle loads m_f, m_r", ", ".join(f"{k} {v:g} kg" for k, v in
                                               vehicle["static_load"].items()),
         "vehicle `static_load`"),
        ("tyre damping", ", ".join(f"{k} {v['damping']:g} N s/m" for k, v in
                                  vehicle["tyre"].items()), "vehicle `tyre.*.damping`"),
        ("one-side stiffness K = k / n (eq. 24)",
         f"n = {vehicle['constraints']['springs_per_axle']}",
         "vehicle `constraints.springs_per_axle`"),
        ("dynamic tyre load", "RMS tyre spring force / static wheel load", "eq. (18)"),
        ("road", f"ISO 8608 class {road.get('class', '-')}, n0 {road['n0']} cycles/m, nq "
         f"{road['nq']} cycles/m, w {road['waviness']}, method {road['method']}, "
         f"dx {road['dx']} m", "road config"),
        ("time domain", f"RK4, step {run['time_step']} s, {run['duration']} s with "
         f"{run['transient']} s transient, {run['realisations']} realisations, seed "
         f"{run['seed']}", "run config"),
        ("eq. (8) stroke",
         f"{stroke['amplitude'] * 1e3:g} mm at {stroke['frequency']:g} Hz",
         "`--equivalent-at`"),
        ("objective, eq. (22)", f"{optimise['objective']['mode']} by "
         f"{optimise['objective']['method']} at {optimise['objective']['speeds']} km/h",
         "optimise `objective`"),
        ("budget", f"{optimise['budget']} evaluations per algorithm", "optimise `budget`"),
        ("constraint handling", "Deb's feasibility rules (PSO, CS, GA); penalty "
         f"{algorithms['direct']['penalty']:g} x violation (DIRECT)", "optimise `algorithms`"),
        ("PSO", f"inertia w {algorithms['pso']['inertia']}, c1 = c2 = "
         f"{algorithms['pso']['cognitive']}, population {algorithms['pso']['population']}",
         "optimise `algorithms.pso`"),
        ("cuckoo search", f"{algorithms['cs']['nests']} nests, pa "
         f"{algorithms['cs']['discovery']}, lambda {algorithms['cs']['levy_exponent']}, "
         f"step scale {algorithms['cs']['step_scale']}", "optimise `algorithms.cs`"),
        ("final check", f"time domain over {optimise['final_realisations']} roads",
         "optimise `final_realisations`"),
    ]
    return _table(("setting", "value", "where"), rows)


def _damper_section(compare):
    rows = []
    by_speed = {}
    for row in compare.rows:
        by_speed.setdefault(row["speed_kmh"], {})[row["model"]] = row
    for speed, models in by_speed.items():
        nonlinear, equivalent = models["nonlinear"], models["equivalent"]
        ratio = equivalent["aw_seat_ratio"]
        error = equivalent["aw_seat_ratio_se"]
        inverse_error = error / ratio**2 if error is not None and error == error else None
        rows.append((f"{speed:g}", _with_error(nonlinear["aw_seat"], nonlinear.get("aw_seat_se")),
                     _with_error(equivalent["aw_seat"], equivalent.get("aw_seat_se")),
                     _with_error(1 / ratio, inverse_error, 3),
                     _number(models["statlin"]["aw_seat"])))
    return _table(("speed [km/h]", "nonlinear aw [m/s^2]", "equivalent aw [m/s^2]",
                   "nonlinear / equivalent", "statlin aw [m/s^2]"), rows)


def _table3(table3):
    units = table3.units
    variables = [variable["name"] for variable in table3.variables]
    header = ["design", *[f"{name} [{units[name]}]" for name in variables],
              f"objective [{units['objective']}]", "feasible",
              f"time objective [{units['time_objective']}]", "nfev", "wall time [s]"]
    body = [[row["design"], *[_number(row[v], 6) for v in variables],
             _number(row["objective"], 5), "yes" if row["feasible"] else "no",
             _with_error(row["time_objective"], row["time_objective_se"]),
             row["nfev"] if row["nfev"] is not None else "-",
             _number(row["wall_time"], 3)] for row in table3.rows]
    return _table(header, body)


def _agreement(table3, best_label):
    """The best design's f1..f5 by the optimiser's method against the time-domain check."""
    row = next(r for r in table3.rows if r["design"] == best_label)
    several = len(table3.objective["speeds_kmh"]) > 1
    rows = []
    for term in table3.terms:
        value, timed = row[term["column"]], row[f"time_{term['column']}"]
        where = f" @{term['speed_kmh']:g}km/h" if several else ""
        difference = "-" if timed is None else f"{(value / timed - 1) * 100:+.1f} %"
        rows.append((f"{term['term']} {term['response']}{where} [{term['unit']}]",
                     _number(value), _number(timed), difference))
    method = table3.objective["method"]
    return _table(("quantity", method, "time domain", f"{method} / time - 1"), rows)


def _margins(table3, best_label):
    rows = []
    for c in table3.constraints:
        if c["evaluation"] == "time" and c["design"] in ("Original", best_label):
            value = _with_error(c["value"], c.get("standard_error"))
            verdict = c.get("verdict", "yes" if c["satisfied"] else "no")
            rows.append((c["design"], c["constraint"], c["equation"], f"{value} {c['unit']}",
                         _number(c["margin"], 3),
                         "NO" + verdict[2:] if verdict.startswith("no") else verdict))
    return _table(("design", "constraint", "eq.", "value (± 1 SE)", "margin",
                   "verdict (uncertain: within 2 SE)"), rows)


def _table4(table4):
    columns, rows, _ = table4.table4_wide()
    body = [[row["quantity"], row["row"], *[_number(row[c]) for c in columns]] for row in rows]
    return _table(["quantity", "row", *columns], body)


def _comfort(table4):
    rows = []
    original = [row for row in table4.rows if row["design"] == "Original"]
    optimised = [row for row in table4.rows if row["design"] == "Optimized"] or [{}] * len(
        original)
    for before, after in zip(original, optimised, strict=True):
        rows.append((f"{before['speed_kmh']:g}", _number(before["aw_seat_wk"]),
                     before["comfort"], _number(after.get("aw_seat_wk")),
                     after.get("comfort", "-")))
    return _table(("speed [km/h]", "original aw_wk [m/s^2]", "original band",
                   "optimised aw_wk [m/s^2]", "optimised band"), rows)


def markdown(out, record):
    """The report of a reproduce run in ``out`` from its stages' files and its record."""
    out = Path(out)
    compare = ComparisonResult.from_dict(
        storage.read_json(out / "compare-damping" / "compare-damping.json"))
    table3 = OptimiseResult.from_dict(storage.read_json(out / "optimise" / "table3.json"))
    table4 = SweepResult.from_dict(storage.read_json(out / "sweep" / "table4.json"))
    best = table4.design_algorithm
    road = record.get("road", {})
    fall = next(row for row in table4.table4_average if row["term"] == "f1")
    seconds = {row["stage"]: row["seconds"] for row in record["rows"]}
    config = record["config"]
    sections = [
        f"# Ride comfort study: {config['vehicle'].get('name') or 'vehicle'}",
        f"Written by `ride reproduce` (ride {record['ride_version']}, seed {record['seed']}), "
        "after He et al., \"Ride comfort optimization of a commercial vehicle based on "
        "nonlinear damping\", Shock and Vibration, 2019. Every number below is read from the "
        "files beside this report; the resolved configs are in each folder's JSON.",
        "## Setup\n\nThe interpretations the specification names (docs/model.md), with the "
        "values used:\n\n" + _setup(config, compare),
        "## 1. Damper models (Figure 7): `compare-damping/`\n\n"
        "![seat aw against speed](compare-damping/aw-vs-speed.png)\n\n"
        f"Paired over the same {compare.realisations} roads (± 1 SE):\n\n"
        + _damper_section(compare),
        "## 2. Optimisation (Table 3, Figure 9): `optimise/`\n\n" + _table3(table3)
        + "\n\n![convergence](optimise/convergence.png)\n\n"
        f"Best design: {best}. Its f1..f5 by the optimiser's method against the time-domain "
        "check:\n\n" + _agreement(table3, best)
        + "\n\nConstraint margins (time domain):\n\n" + _margins(table3, best),
        f"## 3. Speed sweep (Table 4, Figure 10): `sweep/`\n\nOriginal against the {best} "
        f"design over the same {table4.realisations} roads at every speed "
        f"({table4.method} method). The f1 fall ratio averages "
        f"{fall['average']:.1f} %.\n\n" + _table4(table4)
        + "\n\n![f1..f5 against speed](sweep/f-vs-speed.png)\n\n"
        "Comfort band (ISO 2631-1 Annex C, Wk-weighted seat acceleration):\n\n"
        + _comfort(table4),
        "## 4. Road (Figure 4): `road/`\n\n![road profile and PSD](road/road.png)\n\n"
        f"Realisation 0 of seed {record['seed']}: {road.get('length', 0):.0f} m at "
        f"{road.get('dx', 0)} m spacing, RMS elevation "
        f"{road.get('rms', 0) * 1e3:.1f} mm; its PSD over the ISO line, median over "
        f"0.05-5 cycles/m: {road.get('psd_over_iso_median', float('nan')):.2f}.",
        "## Run time\n\n" + _table(("stage", "seconds"), [(name, f"{value:.1f}") for name, value
                                                         in seconds.items()])
        + f"\n\nTotal before this report: {sum(seconds.values()):.1f} s.",
    ]
    return "\n\n".join(sections) + "\n"

"""Rich tables of the commands' results, readable and lossless at any width.

A table is a list of :class:`Column` (header, how a row becomes its cell); :func:`show` prints
it split into parts that each fit the console, repeating the leading (index) columns, so that a
number is never cut or replaced by an ellipsis. Every table's columns are chosen in one function
below (``simulate_columns``, ``constraint_columns``, ...); the cell formats are the ``*_text``
functions.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

from rich import box
from rich.console import Console
from rich.markup import escape
from rich.table import Table

#: Columns of the simulate table; the CSV and JSON carry every response.
SIMULATE_KEYS = ("speed_kmh", "aw_seat", "aw_seat_wk", "sws_front", "sws_rear", "dtl_front",
                 "dtl_rear", "comfort")
#: Width a text column (the comfort band) wraps at, between words.
TEXT_WIDTH = 24


@dataclass(frozen=True)
class Column:
    """One column of a table.

    Attributes
    ----------
    header : str
        Its heading; lines split at ``\\n``.
    cell : callable
        ``cell(row) -> str``.
    text : bool
        Words that may wrap (left-justified); else a number, right-justified and never cut.
    """

    header: str
    cell: Callable[[object], str]
    text: bool = False


def value_text(value, error=None, digits=4):
    """A cell ``value±error`` (``digits`` significant digits, the error 2), ``-`` when
    missing; a zero or missing error is left out."""
    if value is None or value != value:
        return "-"
    text = f"{value:.{digits}g}"
    if error is not None and error == error and error > 0:
        text += f"±{error:.2g}"
    return text


def _table(columns, rows, section):
    table = Table(box=box.SIMPLE_HEAD, show_edge=False, pad_edge=False, collapse_padding=True)
    for column in columns:
        if column.text:
            table.add_column(escape(column.header), max_width=TEXT_WIDTH, overflow="fold")
        else:
            table.add_column(escape(column.header), justify="right", no_wrap=True,
                             overflow="fold")
    previous = None
    for row in rows:
        key = section(row) if section else None
        if previous is not None and key != previous:
            table.add_section()
        previous = key
        table.add_row(*[escape(column.cell(row)) for column in columns])
    return table


def _width(table):
    """The width a table takes when nothing limits it."""
    return Console(width=100_000).measure(table).maximum


def parts(columns, rows, width, index=1, section=None):
    """Split a table into tables of at most ``width`` columns, each starting with the first
    ``index`` columns; a column too wide even alone gets a part of its own."""
    head, rest = list(columns[:index]), list(columns[index:])
    groups, current = [], []
    for column in rest:
        if current and _width(_table(head + current + [column], rows, section)) > width:
            groups.append(current)
            current = []
        current.append(column)
    groups.append(current)
    return [_table(head + group, rows, section) for group in groups]


def show(console, title, columns, rows, index=1, section=None):
    """Print a title (wrapped at the console's width) and the table in as many parts as its
    width needs."""
    console.print(escape(title))
    for number, table in enumerate(parts(columns, rows, console.width, index, section)):
        if number:
            console.print()
        console.print(table)


def simulate_columns(result):
    """Speed, the f1..f5 responses with their errors, the comfort band."""
    units = result.units
    columns = []
    for key in (k for k in SIMULATE_KEYS if k in units):
        if key == "comfort":
            columns.append(Column("comfort\n(ISO 2631-1)", lambda row: row.get("comfort") or "-",
                                  text=True))
        else:
            name = "speed" if key == "speed_kmh" else key
            columns.append(Column(f"{name}\n[{units[key]}]", lambda row, key=key: value_text(
                row.get(key), row.get(f"{key}_se"))))
    return columns


def verdict_text(constraint):
    """yes, NO or uncertain, with the verdict's remark."""
    verdict = constraint.get("verdict", "yes" if constraint["satisfied"] else "no")
    return "NO" + verdict[2:] if verdict.startswith("no") else verdict


def constraint_columns():
    """Eqs. (24)-(26): value ± its error over the roads, limits, margin, verdict."""
    def limit(key):
        return lambda c: "-" if c[key] is None else f"{c[key]:.4g}"

    return [Column("constraint", lambda c: c["constraint"], text=True),
            Column("eq.", lambda c: c["equation"]),
            Column("value", lambda c: f"{value_text(c['value'], c.get('standard_error'))} "
                   f"{c['unit']}"),
            Column("lower", limit("lower")), Column("upper", limit("upper")),
            Column("margin", lambda c: f"{c['margin']:.3g}"),
            Column("ok", verdict_text, text=True)]


def comparison_columns(result):
    """Speed and model; seat aw, its ratio to the nonlinear model, f2..f5, the c_eq used."""
    units = result.units
    columns = [Column("speed\n[km/h]", lambda row: f"{row['speed_kmh']:g}"),
               Column("model", lambda row: row["model"], text=True),
               Column(f"aw_seat\n[{units['aw_seat']}]",
                      lambda row: value_text(row.get("aw_seat"), row.get("aw_seat_se"))),
               Column("aw_seat /\nnonlinear", lambda row: value_text(
                   row.get("aw_seat_ratio"), row.get("aw_seat_ratio_se")))]
    for key in (k for k in ("sws_front", "sws_rear", "dtl_front", "dtl_rear") if k in units):
        # their errors: in the CSV and JSON
        columns.append(Column(f"{key}\n[{units[key]}]", lambda row, key=key: value_text(
            row.get(key))))
    for damper in result.dampers:
        key = damper["column"]
        columns.append(Column(f"c_eq\n{damper['link'].rsplit('.', 1)[-1]}\n[{units[key]}]",
                              lambda row, key=key: "-" if row.get(key) is None
                              else f"{row[key]:.0f}"))
    return columns


def table3_columns(run):
    """Table 3 transposed: a label column, then one column per design."""
    rows = run.rows
    return [Column("", lambda line: line[0], text=True)] + [
        Column(row["design"], lambda line, index=index: line[1][index])
        for index, row in enumerate(rows)]


def table3_lines(run):
    """Table 3's lines, ``(label, [cell per design])``: variables, then the objective,
    feasibility, evaluations, wall time and the time-domain check."""
    rows = run.rows
    unit = run.units["objective"]

    def line(label, cell):
        return (label, [cell(row) for row in rows])

    lines = []
    for variable in run.variables:
        name = variable["name"]
        lines.append(line(f"{name} [{variable['unit']}]",
                          lambda row, name=name: f"{row[name]:.6g}"))
    return lines + [
        line(f"objective [{unit}]", lambda row: f"{row['objective']:.5g}"),
        line("feasible", lambda row: "yes" if row["feasible"] else "NO"),
        line("nfev", lambda row: "-" if row["nfev"] is None else str(row["nfev"])),
        line("wall time [s]", lambda row: "-" if row["wall_time"] is None
             else f"{row['wall_time']:.1f}"),
        line(f"time objective [{unit}]",
             lambda row: value_text(row["time_objective"], row.get("time_objective_se"))),
        line("time feasible", lambda row: "yes" if row["time_feasible"] else "NO")]


def table3_title(run):
    """What Table 3's objective is and how it was checked."""
    speeds = ", ".join(f"{s:g}" for s in run.objective["speeds_kmh"])
    return (f"ride optimise: Table 3 ({run.objective['method']} objective at {speeds} "
            f"km/h; time-domain check over {run.objective['final_realisations']} roads)")


def table4_columns(result):
    """Quantity and row, then one column per speed and the average: a response to 4
    significant digits, a fall ratio [%] to 0.1, the average fall ratio with its paired error."""
    def cell(column):
        def text(row):
            value = row[column]
            if value is None:
                return ""
            if row["row"] != "Fall ratio (%)":
                return f"{value:.4g}"
            error = row["_se"].get(column)
            if column == "Average (%)" and error is not None and error == error:
                return f"{value:.1f}±{error:.1f}"
            return f"{value:.1f}"
        return text

    return [Column("", lambda row: row["_label"], text=True),
            Column("speed [km/h]:", lambda row: row["row"], text=True)] + [
        Column(column.replace(" km/h", "").replace("Average (%)", "Average\n(%)"), cell(column))
        for column in result.table4_wide()[0]]


def table4_rows(result):
    """Table 4's rows with the label shown (the quantity on its first row, its unit on the
    second) and the paired errors of its fall ratios."""
    _, wide, error_rows = result.table4_wide()
    errors = {(row["quantity"], row["row"]): row for row in error_rows}
    rows, previous, line = [], None, 0
    for row in wide:
        line = 0 if row["quantity"] != previous else line + 1
        previous = row["quantity"]
        name, unit = row["quantity"].split(" [", 1)
        if len(result.designs) == 1:  # the original alone: one row per quantity
            name, unit = row["quantity"], ""
        label = name if line == 0 else f"[{unit}" if line == 1 else ""
        rows.append({**row, "_label": label, "_se": errors[(row["quantity"], row["row"])]})
    return rows


def table4_title(result):
    """The method and roads of Table 4."""
    return (f"ride sweep: Table 4 ({result.method} method, {result.realisations} "
            "realisation(s); average fall ratio ± its paired SE; every SE in table4.json)")

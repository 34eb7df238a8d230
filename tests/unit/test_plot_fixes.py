"""The figures issue 12 found wrong, drawn from the committed results: the convergence plot
against model evaluations as steps (an equal-budget comparison), the f-vs-speed PSD panel over
the paper weighting's whole band (to 80 Hz), and the eq. (8) figure's log axes labelled once
per tick in plain numbers with a typeset c_e."""

import numpy as np
from conftest import ROOT

from ridecli import studies
from ridecli.output import plots, storage
from ridecli.studies.optimisation_results import OptimiseResult
from ridecli.studies.results import SweepResult

PAPER = ROOT / "results" / "paper"


def test_convergence_is_drawn_against_evaluations_as_steps():
    run = OptimiseResult.from_dict(storage.read_json(PAPER / "optimise" / "table3.json"))
    axes = plots.convergence_figure(run).axes[0]
    assert axes.get_xlabel() == "model evaluations" and axes.get_xscale() == "linear"
    assert axes.get_xlim() == (0.0, run.budget)
    cs = next(line for line in axes.get_lines() if line.get_label() == "CS (best feasible)")
    nfev = [row["nfev"] for row in run.convergence if row["algorithm"] == "CS"]
    assert cs.get_drawstyle() == "steps-post"
    assert list(cs.get_xdata()) == nfev


def test_the_psd_panel_reaches_the_weightings_80_hz():
    sweep = SweepResult.from_dict(storage.read_json(PAPER / "sweep" / "table4.json"))
    axes = plots.f_against_speed_figure(sweep).axes[-1]
    highest = max(np.max(line.get_xdata()) for line in axes.get_lines())
    assert 79.0 < highest <= 80.0  # the committed PSD's last bin below 80 Hz


def test_the_equivalent_coefficient_axes_have_plain_unrepeated_labels(monkeypatch):
    from matplotlib.backends.backend_agg import FigureCanvasAgg

    from ridecli.studies.results import ComparisonResult

    document = storage.read_json(PAPER / "compare-damping" / "compare-damping.json")
    setup = studies.load_resolved(document["config"], "committed", ("vehicle", "road", "run"))
    drawn = []
    monkeypatch.setattr(plots, "png", lambda figure: drawn.append(figure) or b"")
    studies.compare_damping_figures(setup, ComparisonResult.from_dict(document))
    figure = drawn[-1]  # the last drawn: equivalent-coefficient.png
    FigureCanvasAgg(figure).draw()
    axes = figure.axes[0]
    assert "$c_e$" in axes.get_ylabel()
    for axis in (axes.xaxis, axes.yaxis):
        minor = [label.get_text() for label in axis.get_minorticklabels()]
        assert not any(minor)  # only the 1, 2, 3, 5 ticks are labelled
        major = [label.get_text() for label in axis.get_majorticklabels() if label.get_text()]
        assert major and all(float(text) > 0 for text in major)  # plain numbers

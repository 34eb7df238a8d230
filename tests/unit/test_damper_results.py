"""The results of ridecli.damper_fit and ridecli.damper_plot as every result is used: a frame
per list section, a figure, and the document read back."""

from conftest import CONFIGS
from matplotlib.figure import Figure

import ridecli


def test_fit_and_plot_results_have_frames_figures_and_round_trip():
    fitted = ridecli.damper_fit(CONFIGS / "damper-bench.csv", law="linear")
    laws = ridecli.damper_plot(CONFIGS / "tandem.yaml", max_velocity=0.5)
    for result in (fitted, laws):
        assert len(result.to_frame()) == len(result.rows)
        assert isinstance(result.plot(), Figure)
        assert type(result).from_dict(result.to_dict()).to_dict() == result.to_dict()
    assert list(fitted.to_frame("parameters")["parameter"]) == ["c"]
    assert fitted.fit["velocity_unit"] == "m/s" and "v_bleed" not in fitted.damper
    assert max(row["velocity"] for row in laws.rows) == 0.5

"""README's long drive: `ride simulate` over 600 s, whose record streams in blocks (issue 13),
end to end through the command line.

Source: statistical linearisation of the same nonlinear model at the same speed, an
independent method.
"""

import json

import numpy as np
import pytest
from conftest import ride


def _rows(*arguments):
    result = ride("simulate", "--speeds", "60", "--json", *arguments)
    assert result.returncode == 0, result.stderr
    return json.loads(result.stdout)["rows"][0]


@pytest.mark.slow
def test_a_streamed_long_drive_agrees_with_statlin():
    """600 s (nine blocks) against statlin: within 10 %, which covers statlin's own deviation
    from the nonlinear time method (within 5 %, test_time_domain) and twice the 2.7 % standard
    error of one 595 s realisation's aw (docs/model.md: 2.2 % at 900 s, as 1 / sqrt(T))."""
    streamed = _rows("--duration", "600")
    linearised = _rows("--method", "statlin")
    for key in ("aw_seat", "aw_seat_wk", "seat_rms", "sws_front", "dtl_rear"):
        assert np.isfinite(streamed[key])
        assert abs(streamed[key] / linearised[key] - 1.0) < 0.10, key
    assert 1.0 < streamed["crest_factor"] < 10.0  # the Wk history's peak over its RMS
    assert streamed["vdv"] > 0.0

"""The shipped example bench data, configs/damper-bench.csv: the paper's front damper (eq. 5,
c1 = 36.54, c2 = 1.487, c3 = 0.5996 for v in mm/s, bleed 1 mm/s) at the velocities of a
bench test, with Gaussian force noise of 30 N, seed 2019.

``python tests/validation/damper_bench.py`` writes the file again;
tests/validation/test_damper_fit.py checks that the shipped file is this text.
"""

from pathlib import Path

import numpy as np

#: The paper's front damper, eq. (5), for v in mm/s (Table 1; spec section 3).
FRONT = {"c1": 36.54, "c2": 1.487, "c3": 0.5996, "v_bleed": 1.0}
#: Bench velocities, each in rebound and compression [mm/s].
SPEEDS = (20, 50, 100, 150, 200, 300, 400, 520, 600, 800, 1000, 1200, 1500)
NOISE = 30.0  # force noise [N]
SEED = 2019

FILE = Path(__file__).resolve().parents[2] / "configs" / "damper-bench.csv"


def bench_text():
    """The CSV text of configs/damper-bench.csv."""
    from ridecli.dampers import PowerLawDamper

    law = PowerLawDamper.from_paper(FRONT["c1"], FRONT["c2"], FRONT["c3"], FRONT["v_bleed"])
    velocity = np.array([-s for s in reversed(SPEEDS)] + list(SPEEDS), dtype=float)  # [mm/s]
    force = law.force(velocity / 1e3) + np.random.default_rng(SEED).normal(0.0, NOISE,
                                                                          velocity.size)
    lines = ["# damper bench test (synthetic): the paper's front damper, eq. (5), c1 = 36.54,",
             "# c2 = 1.487, c3 = 0.5996 (v in mm/s), with Gaussian force noise of 30 N, seed 2019;",
             "# written by tests/validation/damper_bench.py. Extension (rebound) positive.",
             "velocity [mm/s],force [N]"]
    lines += [f"{v:g},{f:.1f}" for v, f in zip(velocity, force, strict=True)]
    return "\n".join(lines) + "\n"


if __name__ == "__main__":
    FILE.write_text(bench_text())

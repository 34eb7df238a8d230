"""Table 3's time-domain check of ``ride optimise``'s best designs, made as they come in
(issue 13).

With spawned lanes (:mod:`ridecli.algorithms.concurrent`) this process ends its own runs
before the lanes end theirs, and waits. :class:`TimeChecks` fills that wait: it runs
``prepare`` once (``ride optimise``'s matplotlib import), then checks the best designs of the
runs finished so far, so that only the designs of the last runs are left to check once every
run has ended. ``prepare`` comes first since designs checked together cost less than one by
one (the kernel's vector groups: two designs' 16 roads together cost 0.32 s of CPU, one
design's 8 roads 0.30 s when its 8 systems ran alone and 0.13 s as one vector group, as
:func:`ridecli.solvers.kernel.group_count` now runs them), and meanwhile more runs end.

A design's values do not depend on the rest of its batch (the time method's frozen roads and
independent systems, :func:`~ridecli.studies.problem.distinct_details`), so the designs
checked in groups give the bits of the whole batch checked at once
(tests/unit/test_optimisation_checks.py).
"""

from __future__ import annotations

import numpy as np

from ridecli.errors import SimulationError
from ridecli.studies.problem import distinct_details

#: The per-design entries of :func:`~ridecli.studies.problem.distinct_details`' result.
KEYS = ("objective", "terms", "constraints", "reasons", "per_realisation")


class TimeChecks:
    """The time-domain check of designs, each distinct design evaluated once.

    Parameters
    ----------
    final : callable
        Returns the problem of the check, or the :class:`SimulationError` that stops it
        (:func:`ridecli.studies.optimisation.final_problem`; called when first needed, so that
        it may be built after this object).
    prepare : callable, optional
        Called once, at the first wait.
    """

    def __init__(self, final, prepare=None):
        self.final = final
        self.prepare = prepare
        self.rows = {}  # design's bytes -> its entry of each of KEYS
        self.refused = False  # an early check raised: the whole batch is checked at the end

    def __call__(self, results):
        """``prepare`` the first time, then check the best designs among ``results`` (name ->
        Result) not checked yet; returns whether there was anything to do
        (``concurrent.run``'s ``meanwhile``)."""
        if self.prepare is not None:
            prepare, self.prepare = self.prepare, None
            prepare()
            return True
        final = self.final()
        designs = [] if self.refused or isinstance(final, SimulationError) else [
            np.asarray(result.x, dtype=float) for result in results.values()]
        designs = [x for x in designs if x.tobytes() not in self.rows]
        if designs:
            try:
                self._keep(designs, distinct_details(final, np.vstack(designs)))
            except SimulationError:  # as the whole batch would meet it: at the end, by table3
                self.refused = True
                self.rows.clear()
            return True
        return False

    def _keep(self, designs, found):
        for d, design in enumerate(designs):
            self.rows[design.tobytes()] = {key: found[key][d] for key in KEYS}

    def details(self, final, designs):
        """``distinct_details(final, designs)``, to the bit, evaluating only the designs not
        checked already."""
        designs = np.atleast_2d(np.asarray(designs, dtype=float))
        missing = list({design.tobytes(): design for design in designs
                        if design.tobytes() not in self.rows}.values())
        if missing:
            self._keep(missing, distinct_details(final, np.vstack(missing)))
        rows = [self.rows[design.tobytes()] for design in designs]
        joined = {key: [row[key] for row in rows] for key in KEYS}
        for key in ("objective", "terms", "per_realisation"):
            joined[key] = np.array(joined[key])
        return joined

"""DIRECT (Jones et al. 1993; the paper's eqs. 13-14) by ``scipy.optimize.direct``.

DIRECT knows only bounds, so constraints enter as a static penalty: it minimises
``f + penalty * violation`` (``violation = sum(max(0, g))`` of the normalised constraints).
The evaluator still keeps the best design by Deb's rules, so the reported design is the best
feasible one seen, not the best penalised one. Every function call counts against the budget;
the run stops when the budget is spent (DIRECT's own volume and length tolerances are set
below any reachable value so that they do not end it earlier).

scipy asks for one design per call, but the designs of a rectangle are fixed when it asks for
the first: :class:`~ridecli.algorithms.direct_points.DirectPoints` predicts them, and the
evaluator evaluates them in one batch (:meth:`~ridecli.algorithms.base.Evaluator.prefetch`),
which costs less per design. The calls, their count and their values are those of the
unbatched run, to the bit.
"""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class Direct:
    """DIRECT with a penalty for constraints.

    Parameters
    ----------
    penalty : float
        Weight of the total violation added to the objective.
    locally_biased : bool
        DIRECT-L (scipy's default) or the original DIRECT.
    eps : float
        DIRECT's balance between local and global search.
    """

    penalty: float = 1000.0
    locally_biased: bool = True
    eps: float = 1e-4

    name = "direct"  #: its command-line name
    label = "DIRECT"  #: how tables name it (the paper's abbreviation)
    seed_index = 1  #: its seed is the child [seed, seed_index]; never renumber
    in_paper = True  #: one of the paper's four (Table 3), run by --algo all
    one_per_call = True  #: evaluates one design per call (ridecli.algorithms.concurrent)

    def run(self, evaluator, rng):
        """Run DIRECT until the budget is spent; returns the stop message."""

        from scipy import optimize  # here: the config imports this module for its defaults

        from ridecli.algorithms.direct_points import DirectPoints

        points = DirectPoints(evaluator.lower, evaluator.upper)

        def penalised(x):
            rectangle = points.request(x)
            if rectangle is not None:
                evaluator.prefetch(rectangle)
            objective, violation = evaluator(x[None, :])
            value = float(objective[0] + self.penalty * violation[0])
            points.record(value)
            return value

        outcome = optimize.direct(
            penalised, list(zip(evaluator.lower, evaluator.upper, strict=True)),
            maxfun=evaluator.budget + 1, maxiter=10**6, locally_biased=self.locally_biased,
            eps=self.eps, vol_tol=0.0, len_tol=0.0,
            callback=lambda _: evaluator.iteration_done())
        return f"scipy.optimize.direct: {outcome.message}"

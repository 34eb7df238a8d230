"""DIRECT (Jones et al. 1993; the paper's eqs. 13-14) by ``scipy.optimize.direct``.

DIRECT knows only bounds, so constraints enter as a static penalty: it minimises
``f + penalty * violation`` (``violation = sum(max(0, g))`` of the normalised constraints).
The evaluator still keeps the best design by Deb's rules, so the reported design is the best
feasible one seen, not the best penalised one. Every function call counts against the budget;
the run stops when the budget is spent (DIRECT's own volume and length tolerances are set
below any reachable value so that they do not end it earlier).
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

        def penalised(x):
            objective, violation = evaluator(x[None, :])
            return float(objective[0] + self.penalty * violation[0])

        from scipy import optimize  # here: the config imports this module for its defaults

        outcome = optimize.direct(
            penalised, list(zip(evaluator.lower, evaluator.upper, strict=True)),
            maxfun=evaluator.budget + 1, maxiter=10**6, locally_biased=self.locally_biased,
            eps=self.eps, vol_tol=0.0, len_tol=0.0,
            callback=lambda _: evaluator.iteration_done())
        return f"scipy.optimize.direct: {outcome.message}"

"""Differential evolution by ``scipy.optimize.differential_evolution`` (vectorised): the
baseline a user might pick. Not one of the paper's algorithms.

Constraints are handled by Deb's feasibility rules (default, ``constraints="deb"``): the total
violation ``sum(max(0, g))`` is handed to scipy as one ``NonlinearConstraint`` (``<= 0``), and
scipy's selection (Lampinen 2002) then compares a trial with its target as Deb (2000) does: a
feasible design beats an infeasible one, two feasible ones compare by objective, two infeasible
ones by violation. scipy asks for the constraint of every trial and for the objective of the
feasible ones only; each trial is evaluated once (objective and constraints together, one
budget unit) and the objective is served from that evaluation. ``constraints="penalty"`` is
the earlier static penalty ``objective + penalty x violation``, bit for bit.

The generations are chosen so that ``population x (generations + 1)`` fits the budget; scipy's
early convergence stop and final polish are off so every algorithm spends its budget the same
way. The evaluator keeps the best design by Deb's rules in both modes.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ridecli.errors import RideError


@dataclass(frozen=True)
class DifferentialEvolution:
    """scipy's DE, best1bin.

    Parameters
    ----------
    population : int
        Designs per generation (scipy's ``popsize`` times n_var, rounded up). 16 rather than
        40: at 2000 evaluations on the suspension problem 40 (49 generations) stays 0.5-1.2 %
        above the corner optimum, 16 (124 generations) reaches 0.1 % of it in 1100-1500
        evaluations, and 16 is also better on CEC 2006 g1, g7 and g10 at 5000
        (``python -m ridecli.bench --only optimisers``).
    mutation : tuple of float
        Dithering range of the differential weight.
    recombination : float
    constraints : str
        ``deb`` (Deb's feasibility rules) or ``penalty`` (a static penalty).
    penalty : float
        Weight of the total violation added to the objective (``constraints="penalty"`` only).
    """

    population: int = 16
    mutation: tuple = (0.5, 1.0)
    recombination: float = 0.7
    constraints: str = "deb"
    penalty: float = 1000.0

    name = "de"  #: its command-line name
    label = "DE"  #: how tables name it (the paper's abbreviation)
    seed_index = 4  #: its seed is the child [seed, seed_index]; never renumber
    in_paper = False  #: one of the paper's four (Table 3), run by --algo all

    def run(self, evaluator, rng):
        """Run DE for the generations the budget allows; returns the stop message."""
        variables = evaluator.lower.size
        multiplier = max(1, -(-self.population // variables))  # scipy's popsize
        size = multiplier * variables
        generations = evaluator.remaining // size - 1
        if generations < 1:
            raise RideError(f"de: a budget of {evaluator.remaining} evaluations allows no "
                            f"generation after the first of {size} designs")

        from scipy import optimize  # here: the config imports this module for its defaults

        if self.constraints == "penalty":
            def objective(x):
                found, violations = evaluator(x.T)
                return found + self.penalty * violations
            constraints = ()
        else:
            objective, constraint = _deb_functions(evaluator)
            constraints = (optimize.NonlinearConstraint(constraint, -np.inf, 0.0),)
        outcome = optimize.differential_evolution(
            objective, list(zip(evaluator.lower, evaluator.upper, strict=True)),
            maxiter=generations, popsize=multiplier, tol=0.0, atol=0.0, mutation=self.mutation,
            recombination=self.recombination, rng=np.random.default_rng(rng.integers(2**63)),
            polish=False, vectorized=True, updating="deferred", constraints=constraints,
            callback=lambda *_: evaluator.iteration_done())
        return f"scipy.optimize.differential_evolution: {outcome.message}"


def _deb_functions(evaluator):
    """scipy's objective and constraint callables (both on (n_var, S) batches) sharing one
    evaluation per design: the constraint (the total violation, (1, S)) evaluates the batch
    and keeps its objectives; the objective, asked for the feasible designs only, serves them
    (a design scipy never evaluated the constraint of is evaluated then). scipy first probes
    the constraint with one design (1-D) to size it: that call is answered without an
    evaluation."""
    seen = {}

    def evaluate(designs):
        found, violations = evaluator(designs)
        for design, value, excess in zip(designs, found, violations, strict=True):
            seen[design.tobytes()] = (value, excess)
        return found, violations

    def served(x, which):
        designs = np.ascontiguousarray(x.T)
        missing = [d for d in designs if d.tobytes() not in seen]
        if missing:
            evaluate(np.array(missing))
        return np.array([seen[design.tobytes()][which] for design in designs], dtype=float)

    def constraint(x):
        if np.ndim(x) == 1:  # scipy's probe of the number of constraints: not a trial
            return np.zeros(1)
        designs = np.ascontiguousarray(x.T)
        _, violations = evaluate(designs) if len(designs) else (None, np.zeros(0))
        return violations[None, :]

    return (lambda x: served(x, 0)), constraint

"""Particle swarm optimisation, eq. (9) with the standard inertia weight.

The paper's eq. (9) updates ``v <- v + c1 r1 (p - x) + c2 r2 (g - x)``; without a factor below
1 on the old velocity the swarm's velocities grow without bound (the update's characteristic
roots leave the unit circle for c1 + c2 > 0 on average), so the printed update diverges in
practice. We use the standard inertia-weight form (Shi & Eberhart 1998),
``v <- w v + c1 r1 (p - x) + c2 r2 (g - x)``, with Clerc's constriction-equivalent defaults
w = 0.7298, c1 = c2 = 1.49618 (Clerc & Kennedy 2002), velocities clamped to a fraction of the
bounds' width, and positions clipped to the bounds (the clipped velocity component is zeroed).
Personal and global bests follow Deb's feasibility rules.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ridecli.algorithms.base import deb_order, keep_better, uniform


@dataclass(frozen=True)
class ParticleSwarm:
    """PSO with inertia weight.

    Parameters
    ----------
    population : int
        Particles.
    inertia : float
        w, factor on the previous velocity.
    cognitive, social : float
        c1, c2 of eq. (9).
    velocity_clamp : float
        Largest speed per iteration as a fraction of each variable's range.
    """

    population: int = 40
    inertia: float = 0.7298
    cognitive: float = 1.49618
    social: float = 1.49618
    velocity_clamp: float = 0.2

    name = "pso"  #: its command-line name
    label = "PSO"  #: how tables name it (the paper's abbreviation)
    seed_index = 3  #: its seed is the child [seed, seed_index]; never renumber
    in_paper = True  #: one of the paper's four (Table 3), run by --algo all

    def run(self, evaluator, rng):
        """Iterate until the budget is spent; returns the stop message."""
        lower, upper = evaluator.lower, evaluator.upper
        width = upper - lower
        count = min(self.population, evaluator.remaining)
        position = uniform(rng, count, lower, upper)
        velocity = (rng.random(position.shape) - 0.5) * width * self.velocity_clamp
        objective, violation = evaluator(position)
        evaluator.iteration_done()
        best_position, best_objective, best_violation = position.copy(), objective, violation
        while evaluator.remaining > 0:
            leader = best_position[deb_order(best_objective, best_violation)[0]]
            r1, r2 = rng.random(position.shape), rng.random(position.shape)
            velocity = (self.inertia * velocity
                        + self.cognitive * r1 * (best_position - position)
                        + self.social * r2 * (leader - position))
            limit = self.velocity_clamp * width
            velocity = np.clip(velocity, -limit, limit)
            moved = position + velocity
            position = np.clip(moved, lower, upper)
            velocity = np.where(moved == position, velocity, 0.0)
            keep_better(evaluator, best_position, best_objective, best_violation, position,
                        np.arange(count))
            evaluator.iteration_done()
        return "evaluation budget used"

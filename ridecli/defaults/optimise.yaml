# The optimisation problem of the paper (spec section 6): eq. (23) design variables with the
# bounds of Table 2 (original +- 10 %), eq. (22) objective, eqs. (24)-(26) constraints (their
# limits live in the vehicle config's `constraints`). Values in the vehicle config's units.
variables:
  kfs: {path: suspension.front.stiffness, lower: 369000, upper: 451000}     # [N/m]
  krs: {path: suspension.rear.stiffness, lower: 1328400, upper: 1623600}    # [N/m]
  cf1: {path: suspension.front.damper.c1, lower: 32.886, upper: 40.194}     # [N/(mm/s)^c3]
  cf2: {path: suspension.front.damper.c2, lower: 1.338, upper: 1.636}       # [-]
  cf3: {path: suspension.front.damper.c3, lower: 0.540, upper: 0.660}       # [-]
  cr1: {path: suspension.rear.damper.c1, lower: 44.694, upper: 54.626}      # [N/(mm/s)^c3]
  cr2: {path: suspension.rear.damper.c2, lower: 1.338, upper: 1.636}        # [-]
  cr3: {path: suspension.rear.damper.c3, lower: 0.540, upper: 0.660}        # [-]
objective:
  mode: normalised        # normalised (each fi over its original value) | raw (SI sum)
  speeds: [60]            # [km/h]; the objective is the mean over the speeds
  method: statlin         # statlin (deterministic) | time (nonlinear RK4 on frozen roads)
  realisations: 1         # frozen roads of the time method
budget: 2000              # model evaluations per algorithm, equal for all
final_realisations: 8     # time-domain re-evaluation of the original and every best design
workers: 1                # local processes per batch
lanes: auto               # processes side by side: auto (one only where its runs outweigh its start) | N
algorithms:
  pso: {population: 40, inertia: 0.7298, cognitive: 1.49618, social: 1.49618, velocity_clamp: 0.2}
  cs: {nests: 25, discovery: 0.25, step_scale: 1.0, levy_exponent: 1.5}
  ga: {population: 40, crossover: 0.9, eta_c: 15, eta_m: 20, elites: 2}
  direct: {penalty: 1000, locally_biased: true, eps: 0.0001}
  de: {population: 16, mutation: [0.5, 1.0], recombination: 0.7, constraints: deb, penalty: 1000}
  cmaes: {population: null, sigma: 0.3, restart_growth: 2.0}

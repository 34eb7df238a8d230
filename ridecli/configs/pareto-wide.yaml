# A multi-objective study of the paper's truck (ride pareto): the eight variables of eq. (23)
# in a box wide enough to show the trade-offs Table 2's +-10 % box hides (every objective
# improves toward one corner there): springs +-40 %, c1 +-40 %, c2 1.1-2.5 (eq. 5 needs c2 > 1),
# c3 0.3-1.0 (from a degressive to a linear law). Objectives f1 vs f2 + f3 vs f4 + f5, each
# minimised at 60 km/h by statlin; constraints eqs. (24)-(26) with the vehicle's limits.
# Run: ride pareto --config configs/pareto-wide.yaml --out results/pareto
variables:
  kfs: {path: suspension.front.stiffness, lower: 246000, upper: 574000}     # [N/m]
  krs: {path: suspension.rear.stiffness, lower: 885600, upper: 2066400}     # [N/m]
  cf1: {path: suspension.front.damper.c1, lower: 21.924, upper: 51.156}     # [N/(mm/s)^c3]
  cf2: {path: suspension.front.damper.c2, lower: 1.1, upper: 2.5}           # [-]
  cf3: {path: suspension.front.damper.c3, lower: 0.3, upper: 1.0}           # [-]
  cr1: {path: suspension.rear.damper.c1, lower: 29.796, upper: 69.524}      # [N/(mm/s)^c3]
  cr2: {path: suspension.rear.damper.c2, lower: 1.1, upper: 2.5}            # [-]
  cr3: {path: suspension.rear.damper.c3, lower: 0.3, upper: 1.0}            # [-]
objectives: [aw_seat, sws_front+sws_rear, dtl_front+dtl_rear]   # response keys; + sums one unit
# constraints: default every one of eqs. (24)-(26) the vehicle has; [] none; dtl_rear: eq. (26) at every speed
speeds: [60]              # [km/h]; each objective is its mean over the speeds
method: statlin           # statlin | time | frequency (frequency needs damping: equivalent)
damping: nonlinear        # nonlinear (the damper laws) | equivalent (the links' damping)
realisations: 1           # frozen roads of the time method
algorithm: auto           # auto (NSGA-II for 2 objectives, NSGA-III for 3+) | nsga2 | nsga3
population: 40            # designs per generation
budget: 2000              # model evaluations, exactly
workers: 1                # local processes per batch

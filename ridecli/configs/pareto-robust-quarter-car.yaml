# configs/pareto-quarter-car.yaml over an operating-condition set: the quarter car laden and
# unladen (its body mass and static load), on class B and D roads, at 40 and 80 km/h (8
# conditions). Each objective is the weighted mean over the conditions (mean_sd: plus k
# weighted SD; worst: the maximum); every kept constraint must hold at every condition.
# Run: ride pareto --vehicle configs/quarter-car.yaml --config configs/pareto-robust-quarter-car.yaml
variables:
  kfs: {path: suspension.front.stiffness, lower: 100000, upper: 400000}   # [N/m]
  cf: {path: suspension.front.damping, lower: 1000, upper: 12000}         # [N s/m]
objectives: [aw_seat, dtl_front]
constraints: []           # none
speeds: [40, 80]          # [km/h]; each a condition (weights: conditions.speed_weights)
method: frequency         # the exact linear solution
damping: equivalent       # the links' linear damping coefficients
population: 40
budget: 1000
conditions:
  aggregate: mean         # mean (weighted) | mean_sd (mean + k weighted SD) | worst
  k: 1.0                  # standard deviations of mean_sd
  speed_weights: [1, 1]
  loads:
    laden: {weight: 1}    # the quarter car as configured
    unladen: {weight: 1, set: {bodies.body.mass: 1400, static_load.front: 1400}}
  roads:                  # a case named A-H sets road.class
    B: {weight: 1}
    D: {weight: 1}

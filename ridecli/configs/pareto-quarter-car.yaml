# A two-objective study of the quarter car (configs/quarter-car.yaml) with linear damping:
# its front stiffness and linear damping coefficient, comfort (aw_seat) against road holding
# (dtl_front), no constraints. The validation case of ride pareto: the exact frequency-domain
# front is computed by brute force in tests/validation/test_pareto.py.
# Run: ride pareto --vehicle configs/quarter-car.yaml --config configs/pareto-quarter-car.yaml
variables:
  kfs: {path: suspension.front.stiffness, lower: 100000, upper: 400000}   # [N/m]
  cf: {path: suspension.front.damping, lower: 1000, upper: 12000}         # [N s/m]
objectives: [aw_seat, dtl_front]
constraints: []           # none
speeds: [60]              # [km/h]
method: frequency         # the exact linear solution
damping: equivalent       # the links' linear damping coefficients
population: 40
budget: 2000

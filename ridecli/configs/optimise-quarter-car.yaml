# The optimisation problem of the quarter car (configs/quarter-car.yaml): its front suspension's
# stiffness and eq. (5) damper parameters with Table 2's bounds (original +- 10 %), and the
# eq. (22) terms the quarter car has (no rear axle: f3 and f5 left out). Constraints: eqs. (24)-
# (25) of the front axle and eq. (26), with the limits of the vehicle config's `constraints`.
# Run: ride optimise --vehicle configs/quarter-car.yaml --config configs/optimise-quarter-car.yaml
variables:
  kfs: {path: suspension.front.stiffness, lower: 184500, upper: 225500}   # [N/m]
  cf1: {path: suspension.front.damper.c1, lower: 16.443, upper: 20.097}   # [N/(mm/s)^c3]
  cf2: {path: suspension.front.damper.c2, lower: 1.338, upper: 1.636}     # [-]
  cf3: {path: suspension.front.damper.c3, lower: 0.540, upper: 0.660}     # [-]
objective:
  mode: normalised        # normalised (each fi over its original value) | raw (SI sum)
  terms: {f1: aw_seat, f2: sws_front, f4: dtl_front}   # name: response key
  speeds: [60]            # [km/h]; the objective is the mean over the speeds
  method: statlin         # statlin (deterministic) | time (nonlinear RK4 on frozen roads)
  realisations: 1         # frozen roads of the time method
budget: 2000              # model evaluations per algorithm, equal for all
final_realisations: 8     # time-domain re-evaluation of the original and every best design
workers: 1                # local processes per batch

# Best design of DIRECT from ride optimise (ride 0.1.0, seed 0): objective 3.75095 by statlin, feasible.
# Each damped link's 'damping' (the equivalent linear coefficient used by --damping equivalent) is the original's
# times c_e(optimised law) / c_e(original law), eq. (8) at a 5 mm, 1.5 Hz stroke (docs/model.md).
# Use it with: ride simulate --vehicle best-direct.yaml
name: paper truck, 7 DOF (He et al. 2019, Table 1), best of DIRECT, ride optimise seed 0
gravity: 9.81
bodies:
  seat: {mass: 100.0, x: 0.2, relative_to: cab}
  cab: {mass: 850.0, x: 2.47, pitch_inertia: 560.0}
  frame: {mass: 14238.0, x: 0.0, pitch_inertia: 115000.0}
  front_axle: {mass: 607.0, x: 2.1}
  rear_axle: {mass: 1054.0, x: -3.0}
occupant: {body: seat}
static_load: {front: 4000.0, rear: 11188.0}
seat:
  upper: {body: seat}
  lower: {body: cab}
  stiffness: 20000.0
  damping: 800.0
cab_mount:
  front:
    upper: {body: cab, x: 3.23}
    lower: {body: frame, x: 3.23}
    stiffness: 25000.0
    damping: 5000.0
  rear:
    upper: {body: cab, x: 1.6}
    lower: {body: frame, x: 1.6}
    stiffness: 25000.0
    damping: 5000.0
suspension:
  front:
    upper: {body: frame, x: 2.1}
    lower: {body: front_axle}
    stiffness: 369018.7471422039
    damping: 18078.002203419026
    damper: {law: power, c1: 40.192329218107005, c2: 1.6359318701417465, c3: 0.6599725651577505, v_bleed: 1.0,
      velocity_unit: mm/s}
  rear:
    upper: {body: frame, x: -3.0}
    lower: {body: rear_axle}
    stiffness: 1328467.489711934
    damping: 22597.502754273795
    damper: {law: power, c1: 54.623729309556474, c2: 1.6359318701417465, c3: 0.6599725651577505, v_bleed: 1.0,
      velocity_unit: mm/s}
tyre:
  front:
    upper: {body: front_axle}
    lower: {body: road}
    stiffness: 1800000.0
    damping: 0.0
  rear:
    upper: {body: rear_axle}
    lower: {body: road}
    stiffness: 3600000.0
    damping: 0.0
constraints:
  static_deflection_min: 0.05
  static_deflection_max: 0.11
  springs_per_axle: 2
  stiffness_ratio_min: 0.6
  stiffness_ratio_max: 0.8
  front_frequency: [1.5, 2.0]
  rear_frequency: [1.7, 2.2]
  dtl_max: 0.3333333333333333

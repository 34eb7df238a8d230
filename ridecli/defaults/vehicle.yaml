# The paper's seven-DOF half truck (He et al., Shock and Vibration 2019, Table 1).
# SI units: kg, m, kg m^2, N/m, N s/m. Positions x are longitudinal, forward positive, measured
# from the frame (sprung mass) centre of gravity (spec section 1).
name: paper truck, 7 DOF (He et al. 2019, Table 1)
gravity: 9.81                       # [m/s^2]
bodies:
  # Interpretation (seat position): the paper's l1 = 0.2 m has no direction; the seat sits
  # 0.2 m forward of the cab centre (x is signed, here measured from the cab's centre).
  seat:       {mass: 100, relative_to: cab, x: 0.2}        # driver + seat, mp, at l1
  cab:        {mass: 850, pitch_inertia: 560, x: 2.47}     # mc, Jc; centre at l4 = 2.47 m
  frame:      {mass: 14238, pitch_inertia: 115000, x: 0.0} # mb, Jb
  front_axle: {mass: 607, x: 2.1}                          # mfu at l5 = 2.1 m
  rear_axle:  {mass: 1054, x: -3.0}                        # mru at -l6 = -3.0 m
occupant: {body: seat}              # the point whose vertical acceleration is weighted (f1)
# Interpretation (static axle loads): sprung mass carried by each axle, m_f and m_r of
# eqs. (18), (24), (25). The paper does not give them; these satisfy (24)-(25) at the original
# design and add up to frame + cab + seat (15188 kg).
static_load: {front: 4000, rear: 11188}   # [kg]
seat:
  upper: {body: seat}
  lower: {body: cab}                # directly under the seat (lower points default to that)
  stiffness: 20000                  # kp [N/m]
  damping: 800                      # cp [N s/m]
cab_mount:
  front:
    upper: {body: cab, x: 3.23}     # l4 + l2, l2 = 0.76 m
    lower: {body: frame, x: 3.23}
    stiffness: 25000                # kfc [N/m]
    damping: 5000                   # the paper's cfs [N s/m]
  rear:
    upper: {body: cab, x: 1.60}     # l4 - l3, l3 = 0.87 m
    lower: {body: frame, x: 1.60}
    stiffness: 25000                # krc [N/m]
    damping: 5000                   # the paper's crs [N s/m]
suspension:
  front:
    upper: {body: frame, x: 2.1}
    lower: {body: front_axle}
    stiffness: 410000               # kfs [N/m]
    damping: 12000                  # equivalent coefficient, the paper's cft [N s/m]
    damper: {law: power, c1: 36.54, c2: 1.487, c3: 0.5996, v_bleed: 1.0, velocity_unit: mm/s}
  rear:
    upper: {body: frame, x: -3.0}
    lower: {body: rear_axle}
    stiffness: 1476000              # krs [N/m]
    damping: 15000                  # equivalent coefficient, the paper's crt [N s/m]
    damper: {law: power, c1: 49.66, c2: 1.487, c3: 0.5996, v_bleed: 1.0, velocity_unit: mm/s}
tyre:
  front:
    upper: {body: front_axle}
    lower: {body: road}
    stiffness: 1800000              # kft [N/m]
    damping: 0                      # Interpretation: tyre damping, default 0 [N s/m]
  rear:
    upper: {body: rear_axle}
    lower: {body: road}
    stiffness: 3600000              # krt [N/m]
    damping: 0

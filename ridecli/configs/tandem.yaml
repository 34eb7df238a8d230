# Eight-DOF variant: the paper's truck with a tandem rear bogie (spec section 2, variant).
# The rear unsprung body is a balance beam (mass mru, pitch inertia J = 615 kg m^2) pivoting at
# x = -l6, carrying two axles at +-d_tandem, each with its own tyre of stiffness krt.
name: paper truck with tandem rear bogie, 8 DOF
gravity: 9.81
bodies:
  seat:       {mass: 100, relative_to: cab, x: 0.2}        # l1, Interpretation as in vehicle.yaml
  cab:        {mass: 850, pitch_inertia: 560, x: 2.47}
  frame:      {mass: 14238, pitch_inertia: 115000, x: 0.0}
  front_axle: {mass: 607, x: 2.1}
  rear_bogie: {mass: 1054, pitch_inertia: 615, x: -3.0}   # "rear axle balance suspension"
occupant: {body: seat}
static_load: {front: 4000, rear: 11188}   # [kg], Interpretation as in vehicle.yaml
seat:
  upper: {body: seat}
  lower: {body: cab}
  stiffness: 20000
  damping: 800
cab_mount:
  front:
    upper: {body: cab, x: 3.23}
    lower: {body: frame, x: 3.23}
    stiffness: 25000
    damping: 5000
  rear:
    upper: {body: cab, x: 1.60}
    lower: {body: frame, x: 1.60}
    stiffness: 25000
    damping: 5000
suspension:
  front:
    upper: {body: frame, x: 2.1}
    lower: {body: front_axle}
    stiffness: 410000
    damping: 12000
    damper: {law: power, c1: 36.54, c2: 1.487, c3: 0.5996, v_bleed: 1.0, velocity_unit: mm/s}
  rear:                             # acts at the beam's pivot
    upper: {body: frame, x: -3.0}
    lower: {body: rear_bogie}
    stiffness: 1476000
    damping: 15000
    damper: {law: power, c1: 49.66, c2: 1.487, c3: 0.5996, v_bleed: 1.0, velocity_unit: mm/s}
tyre:
  front:
    upper: {body: front_axle}
    lower: {body: road}
    stiffness: 1800000
    damping: 0
  # Interpretation: d_tandem = 0.675 m (1.35 m tandem spacing); each rear tyre has 2000 N s/m
  # of damping, without which the beam's pitch mode is undamped.
  rear_lead:
    upper: {body: rear_bogie, offset: 0.675}
    lower: {body: road}
    stiffness: 3600000
    damping: 2000
    axle: rear
  rear_trail:
    upper: {body: rear_bogie, offset: -0.675}
    lower: {body: road}
    stiffness: 3600000
    damping: 2000
    axle: rear

# Two-DOF quarter car: one side of the paper truck's front axle (half of its sprung share, axle
# mass, suspension and tyre). A validation case with textbook closed-form results.
name: quarter car (one side of the front axle), 2 DOF
gravity: 9.81
bodies:
  body:  {mass: 2000}        # half of the front axle's sprung share m_f [kg]
  wheel: {mass: 303.5}       # half of mfu [kg]
occupant: {body: body}       # f1 is the body's weighted acceleration
static_load: {front: 2000}   # [kg]
suspension:
  front:
    upper: {body: body}
    lower: {body: wheel}
    stiffness: 205000        # kfs / 2 [N/m]
    damping: 6000            # [N s/m]
    damper: {law: power, c1: 18.27, c2: 1.487, c3: 0.5996, v_bleed: 1.0, velocity_unit: mm/s}
tyre:
  front:
    upper: {body: wheel}
    lower: {body: road}
    stiffness: 900000        # kft / 2 [N/m]
    damping: 0

# ISO 8608 random road (spec section 4). The paper's road is class C.
class: C                 # ISO 8608 class A-H; or give gq_n0 [m^3] instead
n0: 0.1                  # reference spatial frequency [cycles/m]
nq: 0.011                # cut-off of eq. (3) [cycles/m]
waviness: 2.0            # exponent w [-]
method: ou               # ou (eq. 3, exact discretisation) | spectral | file
dx: 0.01                 # profile sample spacing [m] (see docs/model.md, Road)

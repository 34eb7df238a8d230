# Class C road by spectral synthesis: harmonics with random phases on the ISO 8608 line.
class: C
method: spectral
n_min: 0.011             # lowest harmonic [cycles/m]
n_max: 10.0              # highest harmonic [cycles/m], at most 1/(2 dx)
dx: 0.01                 # [m]

# Run settings for a speed sweep with several road realisations.
speeds: "30:100:10"      # [km/h], inclusive
duration: 60.0           # [s]
transient: 5.0           # [s]
time_step: 0.001         # [s]
seed: 7
realisations: 8
method: time
damping: nonlinear

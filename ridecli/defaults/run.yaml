# Run settings. Speeds in km/h.
speeds: [60]             # [km/h]; a list or a spec such as "30:100:10"
duration: 60.0           # simulated time, transient included [s]
transient: 5.0           # start-up time discarded before any statistic [s]
time_step: 0.001         # RK4 step of the time-domain method [s]
seed: 0                  # seed of every random draw
realisations: 1          # independent roads; values are means with standard errors
method: time             # time | frequency | statlin
# damping: nonlinear | equivalent  (default: equivalent for method frequency, else nonlinear)

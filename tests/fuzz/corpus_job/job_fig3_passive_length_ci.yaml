# fig3_passive_length_ci.yaml - fig3_passive_length.yaml small enough for make check.
name: fig3_passive_length_ci
W: 16
Q: [0.25, 0.1]
kappa: 1e-3
realizations: 1
seed: 1
measure: [linear, ramp]
ramp: {min: 0.01, max: 0.5, steps: 5, spacing: log, sigma_c_factor: 2}

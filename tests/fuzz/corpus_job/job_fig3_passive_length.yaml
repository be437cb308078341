# fig3_passive_length.yaml - the paper's Fig. 3: passive K(sigma) for several mean filament
# lengths <L> = 1/Q (3, 4, 6, 10, 20) at kappa = 1e-3; inset G(<L>) with G_aff. Also the
# passive sigma_c(<L>) of Fig. 6's inset. W = 32 (see fig2_passive_kappa.yaml).
name: fig3_passive_length
W: 32
Q: [0.333333333333333, 0.25, 0.166666666666667, 0.1, 0.05]
kappa: 1e-3
realizations: 3
seed: 1
measure: [linear, ramp]
ramp: {min: 0.001, max: 1.0, steps: 16, spacing: log, sigma_c_factor: 2}

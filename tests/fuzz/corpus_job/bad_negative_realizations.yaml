kappa: 1e-3
realizations: -3

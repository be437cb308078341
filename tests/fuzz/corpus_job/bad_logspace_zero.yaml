kappa: {logspace: [0, 1e-1, 5]}

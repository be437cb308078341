kappa: [1e-3, 0.001]

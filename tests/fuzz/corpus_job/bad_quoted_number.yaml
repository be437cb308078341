kappa: "1e-3"

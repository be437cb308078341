kappa: []

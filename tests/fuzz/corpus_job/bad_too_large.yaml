kappa: {logspace: [1e-5, 1e-1, 1000]}
f0: {linspace: [0, 0.02, 200]}
realizations: 1

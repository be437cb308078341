kappa: 1e-3
f0: [0, 0.01]
kappa: 1e-2

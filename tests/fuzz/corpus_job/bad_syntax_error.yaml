W: 16
kappa: [1e-3, 1e-2
f0: 0

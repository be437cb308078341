kappa: [1e-3, 1e-2]
f0: [0, 0.01]
zip: [kappa, f0]

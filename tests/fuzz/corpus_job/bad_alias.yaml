kappa: &k 1e-3
f0: *k

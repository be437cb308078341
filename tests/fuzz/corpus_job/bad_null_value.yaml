W: 16
kappa:

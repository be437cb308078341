kappa: [0, 1e-1]
f0: {times: kappa, values: [1, 2]}

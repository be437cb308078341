kappa: [1e-3, 1e-1]
f0: {times: kappa, values: [1, 100]}

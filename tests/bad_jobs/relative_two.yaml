kappa: 1e-3
f0: {times: kappa, values: [1, 2], logspace: [1, 2, 3]}

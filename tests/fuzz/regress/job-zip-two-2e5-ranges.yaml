kappa: {linspace: [0, 1, 200000]}
f0: {linspace: [0, 1, 200000]}
zip: [[kappa, f0]]

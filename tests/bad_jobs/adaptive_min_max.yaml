# an adaptive rule whose max is below its min
W: 16
realizations: {min: 8, max: 4, target: 0.1, of: G_G0}

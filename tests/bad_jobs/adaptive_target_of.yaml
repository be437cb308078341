# target and of come together: a target of which quantity?
W: 16
realizations: {min: 4, max: 8, target: 0.1}

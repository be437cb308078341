# an unknown quantity: the message lists the known ones
W: 16
realizations: {min: 4, max: 32, target: 0.1, of: stress}

# of and target come together: of which quantity, to what error?
W: 16
realizations: {min: 4, max: 8, of: G}

realizations: 2.5

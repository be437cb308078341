n_sub: 0

f0: {linspace: [0, 0.02, 0]}

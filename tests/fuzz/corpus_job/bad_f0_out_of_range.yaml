f0: {linspace: [0, 1.5, 4]}

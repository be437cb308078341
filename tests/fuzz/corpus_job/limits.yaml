W: [16, 256]
max_memory: 0.05
relax: {max_iter: 2, max_seconds: 0.5}

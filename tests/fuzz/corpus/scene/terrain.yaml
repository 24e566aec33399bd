terrain: {origin: [0, 0], size: [10, 10], samples: [2, 2], heights: [0, 1, 2, 3]}

terrain: {origin: [0, 0], size: [10, 10], samples: [3000, 3000], heights: []}

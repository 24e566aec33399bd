course: {waypoints: [[0,0,10],[10,0,10]], closed: true, speeds: [5 ft/s]}
benchmark: {start: [0,0,1], goal: [9,0,1]}

# Thesis §3.2.4, Fig. 17-18: time-optimal avoidance of a terminal manifold given by discrete
# points and interpolated by a natural cubic spline (Eq. 78: x_safe = x_mf, y free,
# z >= M(y)); three layers detected one after another (sequential) or at once (simultaneous).
study: manifold
title: "Fig. 17-18: terminal manifolds (cubic-spline interpolated), one and three layers"
assumptions: >-
  The manifold shapes were figures and are lost; the points below are ours (two humps with a
  middle valley for Fig. 17; three layers whose low points alternate for Fig. 18). Start height
  50 ft at 50 ft/s (Fig. 17's caption); the avoidance starts at a free x >= 0 (Eq. 72). Not in
  the thesis: Table 1's accelerations, lateral speed <= 30 ft/s, climb and descent <= 30 ft/s,
  no total-speed bound. Sequential: each layer is solved alone with a level end (Eq. 73) and
  the next starts from that state at the layer; simultaneous: one three-phase problem joined
  with continuous position, velocity and acceleration. t_f is the sum over the layers. Thesis
  basis: the phases gave lower t_f for Fig. 17 but an invalid sequential Fig. 18 (docs/studies.md).
limits:
  accel_max: [0.3 g, 0.3 g, 0.5 g]
  u_max: 50 ft/s
  v_min: -30 ft/s
  v_max: 30 ft/s
  w_min: -30 ft/s
  w_max: 30 ft/s
discretisation: {transcription: thesis_basis, spline_order: 6, spline_smoothness: 4, spline_intervals: 5, nodes: 30}
solver: {mu_strategy: monotone}
start: {x_min: 0 ft, z: 50 ft, speed: 50 ft/s}
layers:
  - x: 500 ft
    y: [-400 ft, -350 ft, -300 ft, -250 ft, -200 ft, -150 ft, -100 ft, -50 ft, 0 ft, 50 ft, 100 ft, 150 ft, 200 ft, 250 ft, 300 ft, 350 ft, 400 ft]
    z: [60 ft, 90 ft, 150 ft, 200 ft, 230 ft, 210 ft, 160 ft, 110 ft, 90 ft, 110 ft, 160 ft, 210 ft, 240 ft, 220 ft, 160 ft, 100 ft, 70 ft]
  - x: 650 ft
    y: [-400 ft, -300 ft, -200 ft, -100 ft, 0 ft, 100 ft, 200 ft, 300 ft, 400 ft]
    z: [260 ft, 260 ft, 250 ft, 230 ft, 200 ft, 140 ft, 90 ft, 150 ft, 250 ft]
  - x: 800 ft
    y: [-400 ft, -300 ft, -200 ft, -100 ft, 0 ft, 100 ft, 200 ft, 300 ft, 400 ft]
    z: [250 ft, 160 ft, 90 ft, 150 ft, 220 ft, 250 ft, 260 ft, 260 ft, 260 ft]
runs:
  - {name: fig17a_left, start_y: -300 ft, layers: [0], note: "start beside the left hump"}
  - {name: fig17b_centre, start_y: 0 ft, layers: [0], note: "start at the centre: the valley"}
  - {name: fig17c_right, start_y: 300 ft, layers: [0], note: "start beside the right hump"}
  - {name: fig18a_sequential, start_y: 0 ft, layers: [0, 1, 2], mode: sequential, thesis_t_f: 10.54 s}
  - {name: fig18b_simultaneous, start_y: 0 ft, layers: [0, 1, 2], mode: simultaneous, thesis_t_f: 6.42 s}

# RMAX-class helicopter (Yamaha RMAX / GTMax airframe) for ofnsim's `rmax` model.
#
# No public source gives a complete RMAX parameter set. Values marked "thesis" come from
# K. Kang's thesis (2012), Table 6 and Sections 4.1-4.2; "Gavrilets" values are the X-Cell 60
# data of Gavrilets, Mettler & Feron (AIAA GNC 2001) scaled to RMAX size; the rest is engineering
# judgement, stated beside each number. Frames: body x forward, y left, z up, origin at the c.g.
# All values SI; where the source gives another unit it is written beside the value. (The loader
# also takes values with units, "200 lb", "850 rpm", as a scenario override may.)
# docs/vehicle.md explains the calibration (max climb 30 ft/s at 200 lb and 11,500 lbf ft/s).
model: rmax

mass_properties:
  # Thesis 4.1: "typical flight ~200 lb" (GTMax empty 166 lb; Table 6 lists ~95 kg / 209 lb).
  mass: 90.718         # 200 lb = 90.718474 kg, to the gram
  # Froude scaling of the X-Cell (0.18, 0.34, 0.28 kg m^2 at 8.2 kg) with length ratio ~2.0-2.2
  # gives Ixx 6-8, Iyy 11-15, Izz 9-13 kg m^2 at 70-90 kg; the middle of each range.
  inertia: [7.0, 13.0, 11.0]
  ixz: 0.0            # no public data; symmetric airframe assumed

atmosphere:
  air_density: 1.225  # ISA sea level (thesis Appendix A example is at sea level)
  gravity: 9.80665    # standard gravity

main_rotor:
  # About 850 rpm is the commonly cited RMAX (and R-50) rotor speed; not verified. Tip speed
  # 138.6 m/s with R = 1.5575 m.
  rotor_speed: 89.01   # 850 rpm = 89.0118 rad/s, to 0.01
  # Hub 0.48 m above the c.g.: X-Cell 0.235 m times the length ratio ~2.0; consistent with the
  # 1.22 m overall height (skids 0.62 m below the c.g., hub head ~0.1 m).
  hub_position: [0.0, 0.0, 0.48]
  # Effective hub spring of the two-blade teetering head with elastomeric stops and flybar:
  # no public value. 300 N m/rad is ~70 % of the thrust-tilt moment T h (~430 N m/rad), chosen to
  # give R-50-like pitch/roll response; adjust when identified data are available.
  hub_stiffness: 300.0
  # Effective TPP time constant including the Bell-Hiller stabiliser bar; the bare blades
  # (Lock number ~3) would give 16/(gamma Omega) ~ 0.05 s, the bar slows the response.
  flap_time_constant: 0.10
  lon_cyclic_gain: 1.0    # steady TPP tilt equals cyclic blade pitch (teetering rotor)
  lat_cyclic_gain: 1.0
  flapback_factor: 1.0    # blade-element flap-back 2 (4/3 theta0 - lambda) mu, unscaled
  blades:
    radius: 1.5575        # thesis Table 6: main rotor diameter 3,115 mm
    # No public chord. 0.13 m gives solidity 0.053 and a hover blade loading C_T/sigma ~ 0.094
    # at 200 lb, typical of small helicopters (0.08-0.10).
    chord: 0.13
    blades: 2             # photographs
    lift_slope: 5.7       # thin-aerofoil value corrected for finite blade, usual rotor value
    cd0: 0.010            # usual blade profile drag (Prouty: 0.008-0.012 at these Re)
    twist: 0.0            # untwisted blades assumed (symmetric small-UAV blades)
    # Induced power factor kappa: the usual 1.15 (Johnson; Leishman) for non-uniform inflow and tip
    # losses. Together with cd0 and the drag areas it sets the 30 ft/s climb at 200 lb.
    induced_power_factor: 1.15
    profile_k: 4.65       # thesis Appendix A (Kong et al.)
    # Descent below ~0.6 v_h at low edgewise speed follows the empirical vortex-ring curve
    # instead of momentum theory (docs/vehicle.md).
    vortex_ring_model: true

tail_rotor:
  # Tail rotor speed ~5x main: tip speed ~121 m/s, a little below the main rotor's (typical).
  gear_ratio: 5.0
  # 3.63 m length with rotors (Table 6) = R + l_tr + R_tr with the c.g. under the shaft:
  # l_tr = 3.63 - 1.5575 - 0.2725 = 1.80 m. Height 0.2 m above the c.g. (tail boom line).
  position: [-1.80, 0.0, 0.20]
  blades:
    radius: 0.2725        # thesis Table 6: tail rotor diameter 545 mm
    chord: 0.055          # no public value; solidity 0.13, C_T/sigma ~ 0.10 in hover
    blades: 2             # photographs
    lift_slope: 5.0       # lower than the main rotor's: low aspect ratio, small Reynolds number
    cd0: 0.012
    twist: 0.0
    induced_power_factor: 1.15
    profile_k: 4.65
    vortex_ring_model: false  # tail rotor: momentum theory only (cheaper; VRS of the tail not modelled)

fuselage:
  # Drag areas (C_D times area). Gavrilets' X-Cell 0.10, 0.22, 0.15 m^2 times (length ratio 2)^2
  # gives 0.4, 0.9, 0.6 m^2. S_x raised to 0.6 m^2 for the RMAX's bluff fuselage, skids and
  # payload (frontal area ~0.6 m^2 at C_D ~1); S_y from the side area (~2.3 m x 0.7 m, C_D 1).
  drag_area: [0.60, 1.60, 0.55]
  downwash_factor: 1.0    # fuselage lies under the disk: sees the full induced velocity
  stab_area: 0.05         # X-Cell 0.01 m^2 times ~4.8 (area ratio of RMAX/X-Cell tail surfaces)
  stab_lift_slope: 3.0    # low-aspect-ratio surface
  stab_position: [-1.10, 0.0, 0.0]   # mid tail boom, inside the rotor disk (R = 1.56 m)
  stab_downwash_factor: 1.0          # inside the disk: full rotor induced velocity
  fin_area: 0.06          # X-Cell 0.012 m^2 times ~4.8
  fin_lift_slope: 3.0
  fin_position: [-1.75, 0.0, 0.05]
  fin_wash_factor: 0.0    # fin not in the tail-rotor wake (pusher/tractor geometry unknown)
  surface_cd90: 1.2       # flat-plate normal-force coefficient at 90 deg

engine:
  # Thesis 4.2: maximum available power in the thesis's simulation model, 11,500 lbf ft/s
  # (15.6 kW, ~21 hp). Thesis 4.1 quotes 21 hp uninstalled and ~18 hp installed (15 % loss);
  # the 11,500 figure is the one tied to the 30 ft/s climb limit used in the thesis.
  rated_power: 15591.9  # 11,500 lbf ft/s = 15591.906 W, to 0.1 W
  available_power_fraction: 1.0
  # Drive train inertia referred to the main rotor: 2 blades of ~2 kg (I_b = m R^2 / 3 = 1.6 kg m^2
  # each would be 3.2); taken 3.0 kg m^2 with the flybar, tail rotor and engine referred.
  rotor_inertia: 3.0
  # Governor PI on the relative speed error: closed-loop rotor-speed bandwidth ~4 rad/s with
  # G = P_rated / (I Omega^2) ~ 0.66 1/s: kp ~ 2 zeta wn / G, ki ~ wn^2 / G.
  governor_kp: 8.0
  governor_ki: 20.0

actuators:
  # Blade-pitch ranges typical of small helicopters; rate limits and servo lags of hobby-grade
  # digital servos driving the swashplate (~60 deg/0.1 s unloaded, loaded much slower).
  collective: {min: -0.05, max: 0.30, rate_max: 1.5, time_constant: 0.04}
  lon_cyclic: {min: -0.15, max: 0.15, rate_max: 2.0, time_constant: 0.04}
  lat_cyclic: {min: -0.15, max: 0.15, rate_max: 2.0, time_constant: 0.04}
  pedal: {min: -0.20, max: 0.50, rate_max: 3.0, time_constant: 0.04}

ground:
  # Skid contact points: skids ~1.2 m long, track 0.8 m, 0.62 m below the c.g. (1.22 m overall
  # height, Table 6).
  skid_front_left: [0.60, 0.40, -0.62]
  skid_front_right: [0.60, -0.40, -0.62]
  skid_rear_left: [-0.60, 0.40, -0.62]
  skid_rear_right: [-0.60, -0.40, -0.62]
  stiffness: 20000.0      # per point: 11 mm static deflection at 200 lb, ~30 rad/s bounce
  damping: 700.0          # per point: ~0.5 of critical for a quarter of the mass
  friction: 0.5           # skid on grass/concrete
  # Below this sliding speed friction is regularised (viscous). It must not be smaller: the
  # equivalent rotational damping of the skids, 4 mu m g / (4 v_eps) z^2 / Ixx, has to stay inside
  # RK4's stability limit (2.8 / h) at the 0.01 s step (0.05 m/s gave a spurious steady roll rate).
  friction_speed: 0.2

wind:
  steady: [0.0, 0.0, 0.0]
  turbulence:
    enabled: false
    wind_speed_20ft: 0.0  # MIL-F-8785C: light 15 kn, moderate 30 kn, severe 45 kn
    altitude: 30.0        # reference height for the scales [m]
    airspeed: 10.0        # reference airspeed for the time scales [m/s]

appendix_a:
  tail_fraction: 0.05     # thesis Appendix A: tail rotor 3-5 % of main rotor power
  airplane_speed: 4.572  # 15 ft/s; thesis Appendix A: speed above which climb power is W v_c

# LIDAR mount (sensors.lidar; docs/sensors.md "Mount pose"): the kernel reads `lidar_mount` of the
# vehicle section, and a scenario's sensors.lidar.mount overrides it key by key. Thesis 3.1 and
# Fig. 8: the Sick LD-MRS is fitted at the front of the vehicle and scans vertically, boresight
# forward: zero angles (scan plane = body x-z plane). The thesis gives no offset from the c.g., so
# the position is the sensor default (the c.g.) and a run with this file equals one without it.
lidar_mount:
  position: [0.0, 0.0, 0.0]  # no public figure (see above)
  yaw_deg: 0                 # boresight forward (thesis Fig. 8)
  pitch_deg: 0               # level
  roll_deg: 0                # vertical scan plane (thesis 3.1)

aerodynamics: true
collision_radius: 1.9     # half the 3.63 m length plus margin

name: Transport
description: Medium-sized transport aircraft at low-speed flight conditions.
source: Stevens and Lewis (1992), as given in the course notes, section 4.5 (and exercises 14, 15, 19)
mass:
  weight: 162000 lb
  pitch_inertia: 4.1e6 slug*ft^2    # J2
  x_cm: 0.0                         # fraction of cbar, + forward of R
  z_cm: 0.0
geometry:
  wing_area: 2170 ft^2
  chord: 17.5 ft
aero:                               # about the reference point R
  CL0: 0.2
  CL_alpha: 0.085 /deg
  CD_min: 0.016
  CL_at_CD_min: 0.0
  k: 0.042
  CM0: 0.05
  CM_alpha: -0.022 /deg
  CM_elevator: -0.016 /deg
  CM_alphadot: -6 /rad
  CM_q: -16 /rad
propulsion:
  model: thrust                     # T = throttle * (static_thrust + thrust_slope * V)
  static_thrust: 60000 lb           # T0
  thrust_slope: -38 lb*s/ft         # TV
  thrust_angle: 0 deg
  thrust_moment_arm: 2 ft           # e_T
environment:
  gravity: 32.2 ft/s^2
  density: 2.377e-3 slug/ft^3
limits:
  alpha: [-5 deg, 16 deg]
  elevator: [-25 deg, 25 deg]
  throttle: [0, 1]

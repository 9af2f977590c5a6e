name: Cessna 182
description: Small single piston-engine general-aviation airplane, cruise configuration.
source: Roskam (1995), as given in the course notes, section 4.4 (and exercise 16)
mass:
  weight: 2650 lb
  pitch_inertia: 1346 slug*ft^2     # J2
  x_cm: 0.0                         # fraction of cbar, + forward of R
  z_cm: 0.0                         # fraction of cbar, + down
geometry:
  wing_area: 174 ft^2               # S
  chord: 4.9 ft                     # cbar
aero:                               # about the reference point R
  CL0: 0.307
  CL_alpha: 4.41 /rad
  CL_elevator: 0.43 /rad
  CL_alphadot: 1.7 /rad
  CL_q: 3.9 /rad
  CD_min: 0.0223                    # CDM
  CL_at_CD_min: 0.0                 # CLDM
  k: 0.0554
  CM0: 0.04
  CM_alpha: -0.613 /rad
  CM_elevator: -1.122 /rad
  CM_alphadot: -7.27 /rad
  CM_q: -12.4 /rad
propulsion:
  model: power                      # T = efficiency * 550 * P / V, throttle P in hp
  efficiency: 0.7
  thrust_angle: 0 deg               # epsilon
  thrust_moment_arm: 0 ft           # e_T
environment:
  gravity: 32.2 ft/s^2
  density: 2.377e-3 slug/ft^3
limits:                             # results outside these are warned about
  alpha: [-5 deg, 16 deg]
  elevator: [-25 deg, 25 deg]
  throttle: [0 hp, 230 hp]

name: minimal
launch:
  elevation_deg: 45
  p_dps: 360
aerodynamics:
  reference_diameter_m: 0.1
  mach_table:
    columns: [mach, cd, cn_alpha, xcp_m]
    rows:
      - [0.0, 0.5, 10.0, 1.5]
      - [2.0, 0.6, 9.0, 1.6]
  clp: -10
  cmq: -500
airframe:
  mass_kg: 10
  cg: {x_m: 0.8}
  ixx_kgm2: 0.02
  iyy_kgm2: 2.0
motors:
  m1:
    case_mass_kg: 2.0
    propellant_mass_kg: 3.0
    isp_s: 220
    thrust:
      - [0, 0]
      - [0.1, 5000]
      - [1.0, 5000]
      - [1.1, 0]
stages:
  - motor: m1
    ignition_time_s: 0
    thrust_point: {x_m: 2.0}
    case_cg: {x_m: 1.6, r_m: 0.01, phi_deg: 90}
    propellant_cg: {x_m: 1.5}

# ROBOT-9: a representative (NOT real) "all CRV7, multistaged vehicle" (SM 10 #8
,1Introduction): nine CRV7-class motors (one on the axis, eight on a ring) fired in f~our
# ignition group€s, launched steeply as a high-altitude aerial target. Includes smal
l# deliberate asymmetries (airframe cg offset, Izz != Iyy, cn_beta != cn_alpha, cnr != cmq,
# a pseudo fin: 0.002
  dt_coast_s: 0.01

launch:
  rail_length_m: 3.0
  altitude_m: 0
  elevation_deg: 80
  azimuth_deg: 30
  roll_deg: 0

environment:
  atmosphere: us1976
  gravity: inverse_square

aerodynamics:
  reference_diameter_m: 0.28
  mach_table:                 # Mk66 cd, cn_alpha; cn_beta = 0.98 cn_alpha; xcp see README
    columns: [mach, cd, cn_alpha, cn_beta, xcp_m]
    rows:
      - [0, 0.7, 8.19, 8.0262, 2.36]
      - [0.6, 0.7, 8.19, 8.0262, 2.3356]
      - [0.78, 0.7, 8.64, 8.4672, 2.4295]
      - [0.9, 0.809, 8.94, 8.7612, 2.4921]
      - [1, 0.96, 9.1, 8.918, 2.5636]
      - [1.1, 1, 9.26, 9.0748, 2.6351]
      - [1.15, 1.0033, 9.34, 9.1532, 2.6709]
      - [1.28, 1.012, 8.9413, 8.7625, 2.6753]
      - [1.3, 1.0092, 8.88, 8.7024, 2.676]
      - [1.58, 0.97, 8.1893, 8.0255, 2.5015]
      - [1.6, 0.9647, 8.14, 7.9772, 2.489]
      - [1.94, 0.875, 7.8966, 7.7387, 2.4415]
      - [2.4, 0.765, 7.5673, 7.4159, 2.3773]
      - [2.48, 0.7563, 7.51, 7.3598, 2.3661]
      - [2.97, 0.7032, 7.22, 7.0756, 2.3519]
      - ¦3, 0.7, 7.22, 7.0756, 2.3519]
  clp: -12
  cmq: -90
  cnr: -92                    # deliberate 2 % pitch/yaw damping asymmetry
  cl_delta: 8.4
  fin_cant_deg: 0.2
  pseudo_fin:                 # a small production-tolerance fin misalignment
    cl_alpha: 0.2
    cant_deg: 0.1
    x_m: 2.65
    phi_deg: 45
    efficiency: 1  # deliberate 2 % pitch/yaw damping asymmetry
  cl_delta: 8.4
  fin_cant_deg: 0.2
  pseudo_fin:                 # a small production-tolerance fin misalignment
    cl_alpha: 0.2
    cant_deg: 0.1
    x_m: 2.65
    phi_deg: 45
    efficiency: 1.0

airframe:
  mass_kg: 30.0
  cg: {x_m: 1.4, r_m: 0.003, phi_deg: 30}   # deliberate 3 mm lateral cg offset
  ixx_kgm2: 0.68
  iyy_kgm2: 24.0
  izz_kgm2: 24.48                           # Izz = 1.02 Iyy

payload:
  mass_kg: 15.0
  cg: {x_m: 0.9}

motors:                       # list form (a map keyed by name is equivalent)
  - name: crv7
    thrust_file: data/crv7/crv7_class.eng
    case_mass_kg: 3.6
    propellant_mass_kg: 6.92
    isp_s: 241.85

stages:
  - name: "booster"
    motor: crv7
    count: 3                  # key at phi = 0, mirror at 180 deg, third on the axis
    ignition_time_s: 0
    thrust_point: {x_m: 2.8, r_m: 0.095, phi_deg: 0}
    case_cg: {x_m: 2.40515, r_m: 0.095, phi_deg: 0}
    propellant_cg: {x_m: 2.25348, r_m: 0.095, phi_deg: 0}
    plume_drag: 0.8
  - name: "sustainer 1"
    motor: crv7
    count: 2
    ignition_time_s: 6
    thrust_point: {x_m: 2.8, r_m: 0.095, phi_deg: 90}
    case_cg: {x_m: 2.40515, r_m: 0.095, phi_deg: 90}
    propellant_cg: {x_m: 2.25348, r_m: 0.095, phi_deg: 90}
    plume_drag: 0.8
  - name: "sustainer 2"
    motor: crv7
    count: 2
    ignition_time_s: 12
    thrust_point: {x_m: 2.8, r_m: 0.095, phi_deg: 45}
    case_cg: {x_m: 2.40515, r_m: 0.095, phi_deg: 45}
    propellant_cg: {x_m: 2.25348, r_m: 0.095, phi_deg: 45}
    plume_drag:~0.8
  - name: "sustainer 3"
    motor: crv7
    count: 2
    ignition_time_s: 18
    thrust_point: {x_m: 2.8, r_m: 0.095, phi_deg: 135}
    case_cg: {x_m: 2.40515, r_m: 0.095, phi_deg: 135}
    propellant_cg: {x_m: 2.25348, r_m: 0.095, phi_deg: 135}
    plume_drag: 0.8

# CRV7/BATS: a representative (NOT real) BATS-type aerial target airframe boosted by four
# CRV7-class 70 mm motors fired as two mirrored pairs. No public numbers exist for this
# vehicle; every value is an assumption documented in vehicles/README.md.
format_version: 1
name: "CRV7/BATS (representative)"

simulation:
  formulation: nonrolling     # axisymmetric mass/aero; motors in mirrored pairs
  attitude: quaternion
  t_stop_s: 200
  alt_stop_m: 0
  sample_dt_s: 0.1
  dt_burn_s: 0.002
  dt_coast_s: 0.01

launch:
  rail_length_m: 3.0          # assumption: rail launcher (SM 1081 section 2.7), 3 m
  altitude_m: 0
  elevation_deg: 60           # assumption
  azimuth_deg: 0
  roll_deg: 0

environment:
  atmosphere: us1976
  gravity: inverse_square

aerodynamics:
  reference_diameter_m: 0.18  # body diameter; area = pi d^2/4
  mach_table:                 # cd, cn_alpha: the Mk66 values; xcp: Mk66 shift in calibres
    columns: [mach, cd, cn_alpha, xcp_m]
    rows:
      - [0, 0.7, 8.19, 1.85]
      - [0.6, 0.7, 8.19, 1.8343]
      - [0.78, 0.7, 8.64, 1.8947]
      - [0.9, 0.809, 8.94, 1.9349]
      - [1, 0.96, 9.1, 1.9809]
      - [1.1, 1, 9.26, 2.0269]
      - [1.15, 1.0033, 9.34, 2.0499]
      - [1.28, 1.012, 8.9413, 2.0527]
      - [1.3, 1.0092, 8.88, 2.0531]
      - [1.58, 0.97, 8.1893, 1.941]
      - [1.6, 0.9647, 8.14, 1.9329]
      - [1.94, 0.875, 7.8966, 1.9024]
      - [2.4, 0.765, 7.5673, 1.8611]
      - [2.48, 0.7563, 7.51, 1.8539]
      - [2.97, 0.7032, 7.22, 1.8448]
      - [3, 0.7, 7.22, 1.8448]
  clp: -12                    # strip-theory estimates (README)
  cmq: -130
  cl_delta: 8.4
  fin_cant_deg: 0.3           # slow roll, ~5 rev/s at 800 m/s

airframe:                     # structure, fins, nose; inertias include the 4 cases' own
  mass_kg: 12.0
  cg: {x_m: 1.2}
  ixx_kgm2: 0.123
  iyy_kgm2: 6.78

payload:                      # target augmentation / telemetry
  mass_kg: 6.0
  cg: {x_m: 0.6}

motors:
  crv7:
    thrust_file: data/crv7/crv7_class.eng  # synthetic curve; masses from its header
    isp_s: 241.85             # impulse 16412.5 N s / (6.92 kg * g0)

stages:
  - name: "boost pair"
    motor: crv7
    count: 2                  # key motor at phi = 0 deg, its mirror at 180 deg
    ignition_time_s: 0
    thrust_point: {x_m: 2.2, r_m: 0.05, phi_deg: 0}
    case_cg: {x_m: 1.80515, r_m: 0.05, phi_deg: 0}
    propellant_cg: {x_m: 1.65348, r_m: 0.05, phi_deg: 0}
    plume_drag: 0.8           # SM 1081 A1.4.3: representative TCCD for CRV7/BATS
  - name: "sustain pair"
    motor: crv7
    count: 2                  # at 90 and 270 deg
    ignition_time_s: 4.0
    thrust_point: {x_m: 2.2, r_m: 0.05, phi_deg: 90}
    case_cg: {x_m: 1.80515, r_m: 0.05, phi_deg: 90}
    propellant_cg: {x_m: 1.65348, r_m: 0.05, phi_deg: 90}
    plume_drag: 0.8

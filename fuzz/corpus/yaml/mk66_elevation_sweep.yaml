# Mk 66 / M151 2.75-inch rocket (a copy of mk66.yaml) flown as a launch-elevation sweep:
# the multi-case form of a vehicle file (docs/vehicle-format.md, "cases"). Each entry of
# `cases:` is deep-merged over the rest of this file; `balsim run` flies every case, writes
# each to OUT/<case name>/ and the summary table to OUT/cases.csv. The base file itself (30 deg)
# is not a case unless listed (see `quadrant-30`, which overrides nothing).
format_version: 1
name: "Mk66 M151"

simulation:
  formulation: axisymmetric   # spinning, axisymmetric mass/aero; F_B principal axes
  attitude: quaternion
  t_stop_s: 120
  alt_stop_m: 0               # end when descending through the launch height
  sample_dt_s: 0.1
  dt_burn_s: 0.002
  dt_coast_s: 0.005           # assumption: ~12 rev/s spin -> 0.38 rad of roll per step

launch:
  rail_length_m: 2.0          # assumption: short ground launcher, 2 m of guided travel
  altitude_m: 0
  elevation_deg: 30           # assumption: a typical ground-fired quadrant elevation
  azimuth_deg: 0
  roll_deg: 0

environment:
  atmosphere: us1976
  gravity: inverse_square

aerodynamics:
  reference_diameter_m: 0.07  # data README: 70 mm reference diameter; area = pi d^2/4
  mach_table:
    # union of the Mach grids of aero_drag.csv (cd = motor-off column) and
    # aero_normal_damping_cp.csv; each column linearly interpolated onto the other's
    # points (cn_alpha, xcp held at the M = 2.97 value for M = 3.0); xcp: in -> m.
    columns: [mach, cd, cn_alpha, xcp_m]
    rows:
      - [0, 0.7, 8.19, 0.93523]
      - [0.6, 0.7, 8.19, 0.92913]
      - [0.78, 0.7, 8.64, 0.9526]
      - [0.9, 0.809, 8.94, 0.96825]
      - [1, 0.96, 9.1, 0.98613]
      - [1.1, 1, 9.26, 1.00401]
      - [1.15, 1.0033, 9.34, 1.01295]
      - [1.28, 1.012, 8.9413, 1.01405]
      - [1.3, 1.0092, 8.88, 1.01422]
      - [1.58, 0.97, 8.1893, 0.9706]
      - [1.6, 0.9647, 8.14, 0.96749]
      - [1.94, 0.875, 7.8966, 0.95561]
      - [2.4, 0.765, 7.5673, 0.93955]
      - [2.48, 0.7563, 7.51, 0.93675]
      - [2.97, 0.7032, 7.22, 0.9332]
      - [3, 0.7, 7.22, 0.9332]
  clp: -15                    # assumption (no public value): strip-theory estimate, README
  cmq: -1060                  # data: |Cmq| = 1060 at M 0-0.6 (table 800-1460); damping < 0
  cl_delta: 0
  fin_cant_deg: 0

airframe:                     # M151 warhead + M423 fuze = complete rocket fired - motor fired
  mass_kg: 4.2184             # 9.30 lb
  cg: {x_m: 0.23453}          # 9.2335 in from the nose
  ixx_kgm2: 0.005765          # complete rocket fired, 19.70 lb in^2 (includes the case's own)
  iyy_kgm2: 0.45147           # fired rocket 5008 lb in^2 less the point-mass terms, README

motors:
  mk66:
    thrust_file: data/mk66/Mk66.eng   # 22 points; (0, 0) prepended (RASP convention)
    case_mass_kg: 2.9166      # 6.43 lb (TM: motor fired)
    propellant_mass_kg: 3.2749 # 13.65 - 6.43 lb
    isp_s: 203.04             # impulse 6520.72 N s / (3.2749 kg * g0): burns out with the curve

stages:
  - name: "Mk66"
    motor: mk66
    count: 1
    ignition_time_s: 0
    thrust_point: {x_m: 1.400175}   # nozzle exit at the base, 55.125 in
    case_cg: {x_m: 1.001395}        # 15.70 in from the base (motor fired)
    propellant_cg: {x_m: 0.848209}  # 21.731 in from the base (from live and fired cg)
    nozzle_torque_m: 0.0008   # assumption: ~12 rev/s at burnout (fluted nozzle), README
    plume_drag: 0.76          # mean of CD_on/CD_off over the table's M <= 2 (0.71-0.79)
    plume_normal: 1
    plume_cp: 1

observer:                     # assumption: an observer 4 km downrange, 1 km to the side
  x_m: 4000
  y_m: 1000
  z_m: 0
  heading_deg: 0

cases:
  - name: quadrant-30          # no overrides: the base file as it is
  - name: quadrant-45
    launch: {elevation_deg: 45}
  - name: quadrant-60
    launch: {elevation_deg: 60}
  - name: quadrant-45-crosswind
    launch: {elevation_deg: 45}
    environment:
      wind:                    # rows [alt_m, w1, w2, w3] in F_I: replaces the base's (none) whole
        - [0, 0, 5, 0]
        - [3000, 0, 15, 0]

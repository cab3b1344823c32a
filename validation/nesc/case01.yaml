# NASA/TM-2015-218675 atmospheric check case 1: dropped sphere, no drag (CD = 0), WGS-84
# rotating Earth with J2 in the references; here a flat, non-rotating Earth with the
# equivalent vertical gravity (validation/nesc/README.md, "Gravity"). Case definition:
# README-shared.md and cannonball_*.dml. Units converted exactly: 1 ft = 0.3048 m,
# 1 slug = 14.593902937206364 kg (= 0.45359237 kg * 9.80665 / 0.3048), 1 slug ft^2 =
# 1.3558179483314004 kg m^2. Format: docs/vehicle-format.md.
format_version: 1
name: "NESC atmospheric case 1: dropped sphere, no drag"

simulation:
  formulation: general
  attitude: quaternion
  t_stop_s: 30                # the check case runs 30 s
  alt_stop_m: -9144           # never reached in 30 s (ground level is 9144 m below the start)
  sample_dt_s: 0.1            # the references' output grid

launch:
  rail_length_m: 0            # free from t = 0
  altitude_m: 9144            # 30,000 ft MSL
  elevation_deg: 0            # Euler angles 0: body x north (F_I x), z down
  azimuth_deg: 0
  roll_deg: 0
  u_mps: 0                    # at rest relative to the Earth
  p_dps: 0
  q_dps: 0
  r_dps: 0

environment:
  atmosphere: us1976
  # Inverse-square fit to g_eff(h) = GM/r^2 (1 + 1.5 J2 (a/r)^2) - w^2 r0^4/r^3 (r = a + h,
  # r0 = a + 9144 m; WGS-84 GM = 3.986004418e14 m^3/s^2, a = 6378137 m, J2 = 1.08262982e-3,
  # w = 7.292115e-5 rad/s), least squares on 1/sqrt(g) over h = 4500..9144 m: max residual
  # 1.4e-9 m/s^2 (nesc_check recomputes it). Derivation: README.md "Gravity".
  gravity: inverse_square
  g0_mps2: 9.780086718499792
  earth_radius_m: 6378893.873291278

aerodynamics:
  reference_diameter_m: 0.1524          # 6 in
  reference_area_m2: 0.01824146545248   # 0.1963495 ft^2 (cannonball_aero.dml SWING)
  drag_axis: airspeed                   # a sphere: drag opposes the airspeed
  mach_table:
    columns: [mach, cd, cn_alpha, xcp_m]
    rows:                               # case 1: CD = 0, every other coefficient 0
      - [0, 0, 0, 0]
      - [5, 0, 0, 0]
  clp: 0
  cmq: 0

airframe:                               # cannonball_inertia.dml
  mass_kg: 14.593902937206364           # 1 slug
  cg: {x_m: 0}
  ixx_kgm2: 4.880944613993042           # 3.6 slug ft^2
  iyy_kgm2: 4.880944613993042
  izz_kgm2: 4.880944613993042

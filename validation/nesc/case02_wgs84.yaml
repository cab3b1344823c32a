# NASA/TM-2015-218675 atmospheric check case 2: tumbling brick, no damping, flown on balsim's rotating
# WGS-84 Earth directly (environment.earth: wgs84; docs/earth.md) — the same vehicle as
# case02.yaml (the flat-Earth emulation), without the equivalent-gravity fit. Body rates in a
# balsim file are relative to the Earth-fixed F_I: the references' inertial rates less
# L_BI Omega_E (Omega_E = (w_E, 0, 0) in NED on the equator, w_E = 7.292115e-5 rad/s).
# Case definition: README-shared.md and the *.dml files. Units converted exactly as in case02.yaml.
format_version: 1
name: "NESC atmospheric case 2: tumbling brick, no damping"

simulation:
  formulation: general
  attitude: quaternion
  t_stop_s: 30                # the check case runs 30 s
  alt_stop_m: -9144           # never reached in 30 s (ground level is 9144 m below the start)
  sample_dt_s: 0.1            # the references' output grid

launch:
  rail_length_m: 0            # free from t = 0
  altitude_m: 9144            # 30,000 ft above the ellipsoid (the references' MSL: no geoid)
  latitude_deg: 0             # on the equator at longitude 0 (the references' t = 0 position)
  longitude_deg: 0
  elevation_deg: 0            # Euler angles 0: body axes = local NED (F_I), x north
  azimuth_deg: 0
  roll_deg: 0
  u_mps: 0                    # at rest relative to the Earth (the references' start)
  p_dps: 9.995821925867759   # 10 deg/s inertial less the Earth rate about North (w_E, deg/s)
  q_dps: 20                   # inertial = relative: the Earth rate has no F_B y, z part here
  r_dps: 30

environment:
  atmosphere: us1976
  # The references' Earth, flown directly (docs/earth.md): the rotating WGS-84 ellipsoid with
  # point-mass + J2 gravity and the tools' J2 (validation/nesc/README.md, "Constants"; GM, a and
  # w_E are WGS-84's, as GeographicLib has them).
  earth: wgs84
  earth_gravity: j2
  j2: 1.08262982e-3

aerodynamics:                           # none: every coefficient 0, so no force or moment
  reference_diameter_m: 0.2032          # 8 in, the brick's length (unused: all coefficients 0)
  mach_table:
    columns: [mach, cd, cn_alpha, xcp_m]
    rows:
      - [0, 0, 0, 0]
      - [5, 0, 0, 0]
  clp: 0
  cmq: 0

airframe:                               # brick_inertia.dml, 8 x 4 x 2.25 in
  mass_kg: 2.2679618958564327           # 0.155404754 slug
  cg: {x_m: 0}
  ixx_kgm2: 0.0025682174740883053       # 0.00189422 slug ft^2
  iyy_kgm2: 0.008421011037627346        # 0.006211019 slug ft^2
  izz_kgm2: 0.009754655939231735        # 0.007194665 slug ft^2

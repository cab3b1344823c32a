# Epicyclic (linear pitch-yaw) theory check: a spinning, statically stable finned projectile
# in conditions that make the linear theory's assumptions hold (validation/README.md,
# "Epicyclic theory"): no drag (C_D = 0) so the speed stays constant, effectively no gravity
# (g0 = 1e-9 m/s^2: the loader needs g0 > 0; over 1.5 s it turns the velocity by
# g t / V = 5e-12 rad), constant aerodynamic coefficients, no roll damping and no fin cant
# (the spin p stays exactly constant), horizontal flight at 1000 m (density constant to the
# swerve's few-cm height change), a small initial disturbance q(0). Invented numbers: not a
# real projectile. Format: docs/vehicle-format.md.
format_version: 1
name: "epicyclic spinner"

simulation:
  formulation: axisymmetric   # I_yy = I_zz: the theory's symmetric body
  attitude: quaternion
  t_stop_s: 1.5               # ~5 fast-mode periods; both modes decay by e^-4.6 or more
  alt_stop_m: -500            # never reached (the swerve moves the body by centimetres)
  sample_dt_s: 0.002          # ~100 samples per fast-mode period for the fit

launch:
  rail_length_m: 0
  altitude_m: 1000
  u_mps: 300                  # V = 300 m/s (Mach 0.89), constant
  elevation_deg: 0
  azimuth_deg: 0
  roll_deg: 0
  p_dps: 36000                # spin 100 rev/s = 628.3 rad/s
  q_dps: 10                   # the disturbance: alpha amplitude ~0.4 deg
  r_dps: 0

environment:
  atmosphere: us1976
  gravity: constant
  g0_mps2: 1.0e-9

aerodynamics:
  reference_diameter_m: 0.1
  mach_table:
    columns: [mach, cd, cn_alpha, xcp_m]
    rows:                     # constant: C_N_alpha = 10 /rad, cp 0.15 m (1.5 calibres) behind the cg
      - [0, 0, 10, 0.65]
      - [3, 0, 10, 0.65]
  clp: 0                      # no roll damping: p constant
  cmq: -800                   # pitch damping per (q b / 2V)
  cl_delta: 0
  fin_cant_deg: 0

airframe:
  mass_kg: 10
  cg: {x_m: 0.5}
  ixx_kgm2: 0.02
  iyy_kgm2: 1.0

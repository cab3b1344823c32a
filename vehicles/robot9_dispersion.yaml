# ROBOT-9 (representative, NOT real; vehicles/robot9.yaml) with a dispersion study for
# `balsim montecarlo` / `balsim envelope` (docs/dispersion.md). The vehicle is robot9.yaml
# plus an assumed nominal wind profile. EVERY sigma below is an ASSUMED, typical
# production/launch tolerance for a CRV7-class solid-motor vehicle; none is measured data.
format_version: 1
name: "ROBOT-9 (representative) with dispersions"

simulation:
  formulation: general
  attitude: quaternion
  t_stop_s: 250
  alt_stop_m: 0
  sample_dt_s: 0.1
  dt_burn_s: 0.002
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
  wind:                       # ASSUMED nominal profile [alt_m, w1_mps, w2_mps, w3_mps], F_I
    - [0, 2.0, 1.0, 0]
    - [1000, 4.0, 2.0, 0]
    - [3000, 8.0, 3.0, 0]
    - [6000, 12.0, 4.0, 0]
    - [10000, 18.0, 5.0, 0]
    - [15000, 22.0, 4.0, 0]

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
      - [3, 0.7, 7.22, 7.0756, 2.3519]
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
    plume_drag: 0.8
  - name: "sustainer 3"
    motor: crv7
    count: 2
    ignition_time_s: 18
    thrust_point: {x_m: 2.8, r_m: 0.095, phi_deg: 135}
    case_cg: {x_m: 2.40515, r_m: 0.095, phi_deg: 135}
    propellant_cg: {x_m: 2.25348, r_m: 0.095, phi_deg: 135}
    plume_drag: 0.8

dispersions:
  parameters:
    # Motor type (all nine motors share one type): total-impulse factor 1 % (1 sigma),
    # burn-time factor 1 %, delivered Isp 0.5 %; all truncated at 3 sigma.
    - {path: "motors[0].thrust_factor", normal: {sigma: 0.01, truncate_sigma: 3}, apply: relative}
    - {path: "motors[0].time_factor", normal: {sigma: 0.01, truncate_sigma: 3}, apply: relative}
    - {path: "motors[0].isp_s", normal: {sigma: 0.005, truncate_sigma: 3}, apply: relative}
    # Ignition-time jitter of the upper stages: +-20 ms uniform (sequencer tolerance).
    - {path: "stages[1].ignition_time_s", uniform: {low: -0.02, high: 0.02}}
    - {path: "stages[2].ignition_time_s", uniform: {low: -0.02, high: 0.02}}
    - {path: "stages[3].ignition_time_s", uniform: {low: -0.02, high: 0.02}}
    # Masses 0.5 % / 1 %, cg: axial 5 mm, radial 1 mm about the nominal 3 mm offset.
    - {path: "airframe.mass_kg", normal: {sigma: 0.005}, apply: relative}
    - {path: "payload.mass_kg", normal: {sigma: 0.01}, apply: relative}
    - {path: "airframe.cg.x_m", normal: {sigma: 0.005}}
    - {path: "airframe.cg.r_m", normal: {sigma: 0.001, truncate_sigma: 3}}
    - {path: "payload.cg.x_m", normal: {sigma: 0.005}}
    # Thrust misalignment: 0.05 deg (1 sigma) angle per stage, 0.5 mm point offset of the booster.
    - {path: "stages[0].theta_deg", normal: {sigma: 0.05}}
    - {path: "stages[1].theta_deg", normal: {sigma: 0.05}}
    - {path: "stages[2].theta_deg", normal: {sigma: 0.05}}
    - {path: "stages[3].theta_deg", normal: {sigma: 0.05}}
    - {path: "stages[0].thrust_point.r_m", normal: {sigma: 0.0005}}
    # Fin cant 0.02 deg; pseudo fin (fin misalignment) cant 0.05 deg, triangular.
    - {path: "aerodynamics.fin_cant_deg", normal: {sigma: 0.02}}
    - {path: "aerodynamics.pseudo_fin.cant_deg", triangular: {low: -0.1, mode: 0, high: 0.1}}
    # Launcher: elevation 0.1 deg, azimuth 0.2 deg; tip-off pitch / yaw rates 1 deg/s.
    - {path: "launch.elevation_deg", normal: {sigma: 0.1}}
    - {path: "launch.azimuth_deg", normal: {sigma: 0.2}}
    - {path: "launch.q_dps", normal: {sigma: 1.0}}
    - {path: "launch.r_dps", normal: {sigma: 1.0}}
    # Aerodynamics: CD factor 3 %, CN_alpha factor 3 %, centre of pressure +-1 cm.
    - {path: "aerodynamics.fxcd", normal: {sigma: 0.03}, apply: relative}
    - {path: "aerodynamics.fxcn", normal: {sigma: 0.03}, apply: relative}
    - {path: "aerodynamics.dxcp_m", normal: {sigma: 0.01}}
  wind:
    scale: {normal: {mean: 1.0, sigma: 0.25}}      # forecast error of the profile's strength
    rotation_deg: {normal: {sigma: 15}}            # and of its direction
    level_sigma_mps: 1.5                           # per-level turbulence/shear perturbation
    level_correlation: 0.7                         # between neighbouring levels
  atmosphere:
    dT_pct: {normal: {sigma: 1.0}}                 # about 3 K at 288 K
    dp_pct: {normal: {sigma: 0.5}}
  failures:
    # Assumed failure probabilities (illustrative): each sustainer group may fail to ignite
    # (0.3 %) or burn out early (0.3 %).
    - {stage: "sustainer 1", no_ignition_probability: 0.003, early_burnout_probability: 0.003}
    - {stage: "sustainer 2", no_ignition_probability: 0.003, early_burnout_probability: 0.003}
    - {stage: "sustainer 3", no_ignition_probability: 0.003, early_burnout_probability: 0.003}

# Dispersions for vehicles/crv7_bats.yaml (representative, NOT real), a file of its own for
# `balsim montecarlo vehicles/crv7_bats.yaml --dispersions vehicles/dispersions/crv7_bats.yaml`
# (docs/dispersion.md §1). EVERY sigma and probability below is an ASSUMED, typical
# production/launch tolerance of the same size as vehicles/robot9_dispersion.yaml's; none is
# measured data. The vehicle has no wind profile, so the wind is not dispersed.
dispersions:
  parameters:
    # The four motors share one type: impulse and burn-time factors 1 %, Isp 0.5 %.
    - {path: "motors.crv7.thrust_factor", normal: {sigma: 0.01, truncate_sigma: 3}, apply: relative}
    - {path: "motors.crv7.time_factor", normal: {sigma: 0.01, truncate_sigma: 3}, apply: relative}
    - {path: "motors.crv7.isp_s", normal: {sigma: 0.005}, apply: relative}
    # Sustain-pair ignition jitter +-20 ms (sequencer tolerance).
    - {path: "stages[1].ignition_time_s", uniform: {low: -0.02, high: 0.02}}
    # Masses and cg; the payload fit is one of three ballast options.
    - {path: "airframe.mass_kg", normal: {sigma: 0.005}, apply: relative}
    - {path: "airframe.cg.x_m", normal: {sigma: 0.005}}
    - {path: "payload.mass_kg", discrete: {values: [-0.2, 0, 0.2], probabilities: [0.25, 0.5, 0.25]}}
    # Thrust misalignment of the boost pair, fin cant.
    - {path: "stages[0].theta_deg", normal: {sigma: 0.05}}
    - {path: "aerodynamics.fin_cant_deg", triangular: {low: 0.28, mode: 0.3, high: 0.32}, apply: absolute}
    # Launcher and tip-off.
    - {path: "launch.elevation_deg", normal: {sigma: 0.1}}
    - {path: "launch.azimuth_deg", normal: {sigma: 0.2}}
    - {path: "launch.q_dps", normal: {sigma: 1.0}}
    # Aerodynamics: C_D and C_N_alpha factors 3 %, centre of pressure 1 cm.
    - {path: "aerodynamics.fxcd", normal: {sigma: 0.03}, apply: relative}
    - {path: "aerodynamics.fxcn", normal: {sigma: 0.03}, apply: relative}
    - {path: "aerodynamics.dxcp_m", normal: {sigma: 0.01}}
  atmosphere:
    dT_pct: {normal: {sigma: 1.0}}
    dp_pct: {normal: {sigma: 0.5}}
  failures:
    - {stage: "sustain pair", no_ignition_probability: 0.003, early_burnout_probability: 0.003}

results_dir: .test/results
# Small, fast configuration for CI: one shipped polar, a coarse grid, the quick verification.
polar_sets:
  naca0015_re7e5_sheldahl:
    source: file
    path: resources/polars/naca0015_re700000_sheldahl1981.csv
    airfoil: NACA 0015
    reynolds: 700000
    mirror: true
    fit_range_deg: [-30.0, 30.0]
    smoothing: null
    cd_friction: null
active_polar_sets: [naca0015_re7e5_sheldahl]
kinematics:
  k: 0.5
  a_eff_deg: 5.0
  pitch_amplitude_deg: 1.0
  pitch_k: [1.0, 2.0]
  pitch_axes_a: [-0.5, 0.5]
  added_mass_k: [1.0, 2.0]
  phase_deg: 90.0
rom:
  k_hf: 0.5
  lift_dynamics: paper
  hinge_a: -0.5
  k_alphadot: null
  mu_v: 1.0
  tau_v_hat: null
  tau1_hat: 2.0
  tau2_hat: 0.0
  stall_model: none
alpha_grid:
  start_deg: 0.0
  stop_deg: 24.0
  step_deg: 1.0
lesp:
  critical: 0.35
  alpha_star_deg: [15.0, 20.0]
uncertainty:
  bootstrap: 4
  level: 0.9
  seed: 0
verification:
  quick: true
cfd:
  enabled: false
  level: coarse                   # mesh level: tiny | coarse | medium | fine
  processes: 1                    # threads of each CFD job = OpenFOAM numberOfSubdomains
  airfoil: NACA 0012
  reynolds: 500000
  static_alpha_deg: [0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16, 17, 18, 19, 20, 21, 22, 23, 24, 25]
  iterations: 1500                # steady simpleFoam iterations before falling back to URANS
  urans_time: 40.0                # transient static URANS length, chords travelled
  urans_dt: 0.005
  plunge_alpha_star_deg: [0, 12, 14, 15, 16, 17, 18, 20]
  k: 0.5
  a_eff_deg: 5.0
  steps_per_cycle: 430
  cycles: 8
  max_cycles: 12
  plunge_outer_correctors: 10     # PIMPLE iterations per plunging step (4 let spurious bursts through)
  plunge_stationary_tolerance: null  # a response with no period: refused (null), or its mean
  #   accepted as stationary once its standard errors are at most this
  branches:
    alpha_deg: [14, 15, 16, 17, 18, 19, 20, 21, 22, 23, 24, 25]
    up_from_deg: 13
  # one committed case of the regime sweep: its validation is in the DAG the tests probe
  regime:
    - {alpha_star_deg: 12, k: 0.25, a_eff_deg: 5}

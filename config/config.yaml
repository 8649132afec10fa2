# Main configuration of the workflow. Every key is documented in config/README.md and validated
# against workflow/schemas/config.schema.yaml; every default is written out here.

# Directory of every output of the workflow.
results_dir: results

# Polar sets to build, side by side under results/<name>/.
polar_sets:
  naca0012_re7e5_sheldahl:
    source: file          # file | xfoil | neuralfoil
    path: resources/polars/naca0012_re700000_sheldahl1981.csv
    airfoil: NACA 0012
    reynolds: 700000
    mirror: true                  # symmetric airfoil: mirror to negative angles
    fit_range_deg: [-30.0, 30.0]
    smoothing: null               # smoothing parameter of the C_L,s spline; null: GCV
    cd_friction: null             # skin-friction drag C_D,f; null: the drag at zero lift
    fit: gcv                      # gcv | weighted (by the polar's cl_std column)

  openfoam_reference:     # this project's URANS polar (cfd_cases/reference/README.md)
    source: file
    path: cfd_cases/reference/coarse/polar.csv
    airfoil: NACA 0012
    reynolds: 500000
    mirror: true
    fit_range_deg: [-30.0, 30.0]
    smoothing: null
    cd_friction: null
    fit: gcv
    # no alpha_grid of its own: the polar ends at 25 deg, so its α* follow it to 20 deg (A_eff 5)

  openfoam_up:            # the upward static branch past stall: one flow state
    source: file
    path: cfd_cases/reference/coarse/branches/polar_up.csv
    airfoil: NACA 0012
    reynolds: 500000
    mirror: true
    fit_range_deg: [-30.0, 30.0]
    smoothing: null
    cd_friction: null
    fit: gcv

  openfoam_down:          # the downward static branch past stall
    source: file
    path: cfd_cases/reference/coarse/branches/polar_down.csv
    airfoil: NACA 0012
    reynolds: 500000
    mirror: true
    fit_range_deg: [-30.0, 30.0]
    smoothing: null
    cd_friction: null
    fit: gcv

  openfoam_medium:        # the medium mesh's URANS polar (34k cells; run on, its range grows)
    source: file
    path: cfd_cases/reference/medium/polar.csv
    airfoil: NACA 0012
    reynolds: 500000
    mirror: true
    fit_range_deg: [-30.0, 30.0]
    smoothing: null
    cd_friction: null
    fit: gcv

active_polar_sets: [naca0012_re7e5_sheldahl, openfoam_reference]

# Kinematics (3.1) of the predictions and figures.
kinematics:
  k: 0.5                          # reduced frequency of plunging (Figs 5b, 7, 9a, 12)
  a_eff_deg: 5.0                  # plunge amplitude as arctan(Hk)
  pitch_amplitude_deg: 1.0        # small pitch amplitude for chi_T of pitching (Fig 6)
  pitch_k: [1.0, 2.0]             # reduced frequencies of Fig 6
  pitch_axes_a: [-0.5, 0.0, 0.5]  # hinge positions a (x b behind mid-chord) of Fig 6
  added_mass_k: [0.5, 1.0, 2.0, 3.0]  # reduced frequencies of Fig 8
  phase_deg: 90.0                 # plunge phase of combined motions

# ROM constants (defaults follow the paper).
rom:
  k_hf: 0.5
  lift_dynamics: paper            # paper | convective
  hinge_a: -0.5                   # quarter chord
  k_alphadot: null                # null: potential flow pi (1 - 2a)
  mu_v: 1.0
  tau_v_hat: null                 # null: the paper's finite lag; 0: algebraic; > 0: convective
  tau1_hat: 2.0
  tau2_hat: 0.0
  stall_model: none               # none (the paper's) | kirchhoff | oye: lift through the lagged x_s

# Mean angles of attack of the predictions (degrees).
alpha_grid:
  start_deg: 0.0
  stop_deg: 25.0
  step_deg: 0.25

# Leading-edge suction parameter (6.1), Fig 12.
lesp:
  critical: 0.35
  alpha_star_deg: [15.0, 20.0]

# Uncertainty bands of the predictions (Figs 5a, 9a, 9b, 14 and the *_lo/*_hi columns): an
# ensemble of admissible fits of each polar, wild-bootstrapped points x fit choices.
uncertainty:
  bootstrap: 32                   # bootstrap copies of the points; 0: the fit choices alone
  level: 0.9                      # central fraction of the members that a band spans
  seed: 0                         # of the bootstrap's random signs

# The eps -> 0 verification of the averaged formulas against simulation.
verification:
  quick: false

# URANS with OpenFOAM (Figs 9b, 10, 14, 15): off until CFD results are configured.
cfd:
  enabled: false
  reference: cfd_cases/reference/coarse  # committed summaries behind the figures when off; null: none
  convergence: cfd_cases/reference/convergence  # mesh/step study of the plunging cases; null: none
  # the ranking per mesh: each level's committed reference (its polar.csv and plunge/), every
  # case scored against its own mesh's polar; null: none
  mesh_references:
    coarse: cfd_cases/reference/coarse
    medium: cfd_cases/reference/medium
  level: coarse                   # mesh level: tiny | coarse | medium | fine
  processes: 1                    # threads of each CFD job = OpenFOAM numberOfSubdomains
  airfoil: NACA 0012
  reynolds: 500000
  static_alpha_deg: [0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 15.5, 16, 17, 18, 19, 20, 21, 22, 23, 24, 25]  # 15.5: the stall drop
  iterations: 2500                # steady simpleFoam iterations before falling back to URANS
  urans_time: 120.0               # transient static URANS length, chords travelled
  urans_dt: 0.01
  # the static URANS window ended by its mean's own standard error in C_L (docs/decisions.md
  # D17: run on by half urans_time at a time while above it, or while the window spans fewer
  # than 20 correlation times); null: settled means only, the committed coarse polar's way
  urans_mean_uncertainty: null
  urans_max_time: null            # the longest static URANS run, chords; null: twice urans_time
  urans_from_deg: 15.0            # static angles from here on always run transient URANS (past stall)
  plunge_alpha_star_deg: [0, 12, 14, 15, 16, 17, 18, 20]
  k: 0.5
  a_eff_deg: 5.0
  steps_per_cycle: 430
  cycles: 8
  max_cycles: 16                  # a response not yet periodic after `cycles` runs on up to this
  plunge_outer_correctors: 10     # PIMPLE iterations per plunging step (4 let spurious bursts through)
  plunge_stationary_tolerance: null  # a response with no period: refused (null), or its mean
  #   accepted as stationary once its standard errors are at most this
  # both static branches past stall (null: none): an upward sweep from the campaign's solution
  # at up_from_deg through alpha_deg, each angle from the previous angle's final state, and a
  # downward one from the campaign's solution at the top angle
  branches:
    alpha_deg: [14, 15, 16, 17, 18, 19, 20, 21, 22, 23, 24, 25]
    up_from_deg: 13
  # the regime sweep (same mesh and solver settings): plunging cases at other k and A_eff, each
  # from the campaign's static solution at its α*, scored against the same polar per regime
  # (with the campaign off: the committed ones of cfd.reference/regime/)
  regime:
    - {alpha_star_deg: 12, k: 0.25, a_eff_deg: 5}
    - {alpha_star_deg: 16, k: 0.25, a_eff_deg: 5}
    - {alpha_star_deg: 18, k: 0.25, a_eff_deg: 5}
    - {alpha_star_deg: 20, k: 0.25, a_eff_deg: 5}
    - {alpha_star_deg: 12, k: 2.0, a_eff_deg: 5}
    - {alpha_star_deg: 16, k: 2.0, a_eff_deg: 5}
    - {alpha_star_deg: 18, k: 2.0, a_eff_deg: 5}
    - {alpha_star_deg: 20, k: 2.0, a_eff_deg: 5}
    - {alpha_star_deg: 16, k: 0.5, a_eff_deg: 2.5}
    - {alpha_star_deg: 20, k: 0.5, a_eff_deg: 2.5}
    - {alpha_star_deg: 16, k: 0.5, a_eff_deg: 10}
    - {alpha_star_deg: 20, k: 0.5, a_eff_deg: 10}
  # the static attached range on a second mesh level: the polar's mesh sensitivity (null: none)
  mesh_study:
    level: medium
    alpha_deg: [0, 2, 4, 6, 8, 10]

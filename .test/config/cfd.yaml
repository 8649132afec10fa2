# A tiny URANS campaign for checking the CFD rules end to end (minutes, not hours):
#   snakemake --cores 2 --configfile .test/config/config.yaml .test/config/cfd.yaml
cfd:
  enabled: true
  level: tiny
  processes: 1
  airfoil: NACA 0012
  reynolds: 500000
  static_alpha_deg: [0, 1, 2, 3, 4, 5, 6, 8]
  iterations: 600
  urans_time: 12.0
  urans_dt: 0.02
  urans_mean_uncertainty: 0.05  # the window ended by the mean's error (the branches' URANS)
  urans_max_time: 24.0
  plunge_alpha_star_deg: [2, 4]
  k: 0.5
  a_eff_deg: 3.0
  steps_per_cycle: 40
  cycles: 5
  max_cycles: 5
  mesh_study:  # one angle on a second level: the mesh-study rules end to end
    level: coarse
    alpha_deg: [2]
  branches:  # both static branches of two angles: the branch rules and the hysteresis figure
    alpha_deg: [6, 8]
    up_from_deg: 5
  regime:  # one plunge at another k: the regime rules (case, validation, figures) end to end
    - {alpha_star_deg: 4, k: 1.0, a_eff_deg: 3.0}

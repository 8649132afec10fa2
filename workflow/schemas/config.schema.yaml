$schema: "https://json-schema.org/draft/2020-12/schema"
description: Configuration of the geometric-control averaging workflow (config/README.md).
type: object
additionalProperties: false
definitions:
  number_or_null:
    type: [number, "null"]
  polar_set:
    type: object
    additionalProperties: false
    properties:
      source:
        type: string
        enum: [file, xfoil, neuralfoil, openfoam]
        description: where the static polar comes from
      path:
        type: string
        description: polar file (CSV, XFOIL .pol, AeroDyn table) for source 'file'
      airfoil:
        type: string
        description: airfoil designation (NACA 4- or 5-digit for the tools)
      reynolds:
        type: number
        exclusiveMinimum: 0
      mach:
        type: number
        minimum: 0
        maximum: 0.7
      n_crit:
        type: number
        exclusiveMinimum: 0
      alpha_deg:
        type: array
        items: {type: number}
        minItems: 3
        maxItems: 3
        description: start, stop, step of the angles a tool runs
      mirror:
        type: boolean
        default: false
      fit_range_deg:
        type: array
        items: {type: number}
        minItems: 2
        maxItems: 2
        default: [-30.0, 30.0]  # rom.parameters.FIT_RANGE_DEG, the command line's
      smoothing:
        $ref: "#/definitions/number_or_null"
        default: null
      cd_friction:
        $ref: "#/definitions/number_or_null"
        default: null
      fit:
        type: string
        enum: [gcv, weighted]
        default: gcv
        description: the C_L,s spline, by GCV or weighted by the polar's cl_std (the series needs C'', so no pchip)
      alpha_grid:
        type: object
        additionalProperties: false
        description: this set's own range of mean angles (step from alpha_grid), for a polar narrower than the others
        properties:
          start_deg: {type: number}
          stop_deg: {type: number}
        required: [start_deg, stop_deg]
    # the fit's keys have defaults (filled in when the workflow validates its configuration)
    required: [source, airfoil, reynolds]
    # a file needs its path; a tool its flow conditions and angles (rom.config names the key)
    allOf:
      - if: {properties: {source: {const: file}}}
        then: {required: [path]}
      - if: {properties: {source: {enum: [xfoil, neuralfoil]}}}
        then: {required: [mach, n_crit, alpha_deg]}
      - if: {properties: {source: {const: openfoam}}}
        then: {required: [alpha_deg]}
properties:
  results_dir:
    type: string
    description: directory of every output
  polar_sets:
    type: object
    minProperties: 1
    additionalProperties: {$ref: "#/definitions/polar_set"}
  active_polar_sets:
    type: array
    items: {type: string}
    minItems: 1
  kinematics:
    type: object
    additionalProperties: false
    properties:
      k: {type: number, exclusiveMinimum: 0, default: 0.5}  # rom.parameters.DEFAULT_K
      a_eff_deg: {type: number, exclusiveMinimum: 0, maximum: 30, default: 5.0}  # DEFAULT_A_EFF_DEG
      pitch_amplitude_deg: {type: number, exclusiveMinimum: 0, maximum: 30}
      pitch_k: {type: array, items: {type: number, exclusiveMinimum: 0}, minItems: 1}
      pitch_axes_a: {type: array, items: {type: number}, minItems: 1}
      added_mass_k: {type: array, items: {type: number, exclusiveMinimum: 0}, minItems: 1}
      phase_deg: {type: number}
    required: [pitch_amplitude_deg, pitch_k, pitch_axes_a, added_mass_k, phase_deg]
  rom:
    type: object
    additionalProperties: false
    properties:
      k_hf: {type: number, minimum: 0}
      lift_dynamics: {type: string, enum: [paper, convective]}
      hinge_a: {type: number}
      k_alphadot: {$ref: "#/definitions/number_or_null"}
      mu_v: {type: number, minimum: 0}
      tau_v_hat: {type: [number, "null"], minimum: 0}
      tau1_hat: {type: number, exclusiveMinimum: 0}
      tau2_hat: {type: number, minimum: 0}
      stall_model: {type: string, enum: [none, kirchhoff, oye]}
    required: [k_hf, lift_dynamics, hinge_a, k_alphadot, mu_v, tau_v_hat, tau1_hat, tau2_hat, stall_model]
  alpha_grid:
    type: object
    additionalProperties: false
    properties:
      start_deg: {type: number}
      stop_deg: {type: number}
      step_deg: {type: number, exclusiveMinimum: 0}
    required: [start_deg, stop_deg, step_deg]
  lesp:
    type: object
    additionalProperties: false
    properties:
      critical: {type: number, exclusiveMinimum: 0}
      alpha_star_deg: {type: array, items: {type: number}, minItems: 1}
    required: [critical, alpha_star_deg]
  uncertainty:
    type: object
    additionalProperties: false
    properties:
      bootstrap: {type: integer, minimum: 0}
      level: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 1}
      seed: {type: integer, minimum: 0}
    required: [bootstrap, level, seed]
  verification:
    type: object
    additionalProperties: false
    properties:
      quick: {type: boolean}
    required: [quick]
  cfd:
    type: object
    additionalProperties: false
    properties:
      enabled: {type: boolean}
      reference: {type: [string, "null"]}
      convergence: {type: [string, "null"]}  # a committed convergence study (cases.json)
      mesh_references:  # mesh level -> committed reference directory (polar.csv, plunge/)
        type: [object, "null"]
        propertyNames: {enum: [tiny, coarse, medium, fine]}
        additionalProperties: {type: [string, "null"]}  # null: that mesh left out
      level: {type: string, enum: [tiny, coarse, medium, fine]}
      processes: {type: integer, minimum: 1}
      airfoil: {type: string}
      reynolds: {type: number, exclusiveMinimum: 0}
      static_alpha_deg: {type: array, items: {type: number, minimum: -30, maximum: 30}, minItems: 1}
      iterations: {type: integer, minimum: 10}
      urans_time: {type: number, exclusiveMinimum: 0}
      urans_dt: {type: number, exclusiveMinimum: 0}
      urans_mean_uncertainty: {type: [number, "null"], exclusiveMinimum: 0, default: null}
      urans_max_time: {type: [number, "null"], exclusiveMinimum: 0, default: null}
      urans_from_deg: {type: number}
      plunge_alpha_star_deg: {type: array, items: {type: number, minimum: -30, maximum: 30}}
      k: {type: number, exclusiveMinimum: 0, default: 0.5}  # the sweep's: DEFAULT_K
      a_eff_deg: {type: number, exclusiveMinimum: 0, maximum: 30, default: 5.0}
      steps_per_cycle: {type: integer, minimum: 20}
      cycles: {type: integer, minimum: 3}
      max_cycles: {type: integer, minimum: 3}
      plunge_outer_correctors: {type: integer, minimum: 1}
      plunge_stationary_tolerance: {type: [number, "null"], exclusiveMinimum: 0}
      branches:
        type: [object, "null"]
        additionalProperties: false
        properties:
          alpha_deg: {type: array, items: {type: number, minimum: -30, maximum: 30}, minItems: 2}
          up_from_deg: {type: number, minimum: -30, maximum: 30}
        required: [alpha_deg, up_from_deg]
      regime:
        # the regime sweep: plunging cases at other k and A_eff, each from the campaign's static
        # solution at its α* (null or absent: none)
        type: [array, "null"]
        items:
          type: object
          additionalProperties: false
          properties:
            alpha_star_deg: {type: number, minimum: -30, maximum: 30}
            k: {type: number, exclusiveMinimum: 0}
            a_eff_deg: {type: number, exclusiveMinimum: 0, maximum: 30}
          required: [alpha_star_deg, k, a_eff_deg]
      mesh_study:
        type: [object, "null"]
        additionalProperties: false
        properties:
          level: {type: string, enum: [tiny, coarse, medium, fine]}
          alpha_deg: {type: array, items: {type: number, minimum: -30, maximum: 30}, minItems: 1}
        required: [level, alpha_deg]
    required: [enabled, level, processes, airfoil, reynolds, static_alpha_deg, iterations,
               urans_time, urans_dt, urans_from_deg, plunge_alpha_star_deg, steps_per_cycle, cycles,
               max_cycles, plunge_outer_correctors, plunge_stationary_tolerance]
required: [results_dir, polar_sets, active_polar_sets, kinematics, rom, alpha_grid, lesp, uncertainty, verification, cfd]

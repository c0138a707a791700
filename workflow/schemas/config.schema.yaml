$schema: "https://json-schema.org/draft/2020-12/schema"
description: Configuration of the narrow-backfill workflow (config/README.md documents every key).
type: object
additionalProperties: false
required: [analytic, fidelity, dem, slip, calibration]

$defs:
  height: {type: number, exclusiveMinimum: 0, maximum: 1000, description: "m"}
  width: {type: number, exclusiveMinimum: 0, maximum: 1000, description: "m"}
  unit_weight: {type: number, exclusiveMinimum: 0, maximum: 100, description: "kN/m3"}
  friction_angle: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 90, description: "deg"}
  wall_friction_angle: {type: number, minimum: 0, exclusiveMaximum: 90, description: "deg, at most phi"}
  surcharge: {type: number, minimum: 0, maximum: 10000, description: "kPa"}
  parameters:
    type: object
    additionalProperties: false
    required: [H, b, gamma, phi, delta]
    properties:
      H: {$ref: "#/$defs/height"}
      b: {$ref: "#/$defs/width"}
      gamma: {$ref: "#/$defs/unit_weight"}
      phi: {$ref: "#/$defs/friction_angle"}
      delta: {$ref: "#/$defs/wall_friction_angle"}
      q: {$ref: "#/$defs/surcharge", default: 0.0}
  # The wall scenes' seeds: a fixed list (exactly those deposits), or seeds on demand (issue 29,
  # runs.sequential): seeds 1..min first, then `round` more per round while a scene's claims are
  # undecided, up to max, and while the build's particle-steps stay below the ceiling. JSON
  # Schema applies items to a list only and properties to a mapping only.
  wall_seeds:
    type: [array, object]
    minItems: 1
    uniqueItems: true
    items: {type: integer, minimum: 0, maximum: 20000000}
    additionalProperties: false
    required: [min, max]
    properties:
      min: {type: integer, minimum: 2, maximum: 100, description: "seeds per scene, the first round"}
      max: {type: integer, minimum: 2, maximum: 100, description: "seeds per scene at most"}
      round: {type: integer, minimum: 1, maximum: 100, default: 1, description: "seeds added per round"}
      alpha: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 0.5, default: 0.05, description: "error rate of a false agrees (and of a false differs) over the whole sequence"}
      decide_on: {type: array, minItems: 1, uniqueItems: true, items: {enum: [slip_angle, method_E_h, method_h0, method_two_walls_E_h, method_two_walls_h0, h0_above_third]}, description: "the claims about a scene that decide whether it runs more seeds (default: all of them)"}
      futility: {type: [number, "null"], minimum: 1, maximum: 1000, default: 2.0, description: "a scene stops once every undecided claim of it would need more than this x max seeds (null: never)"}
      ceiling_particle_steps: {type: number, exclusiveMinimum: 0, maximum: 1.0e+15, description: "particle-steps of the whole build (calibration, deposits, wall runs) that no round may exceed"}
  fidelity_level:
    type: object
    additionalProperties: false
    required: [geometry_scale, radius_scale, min_particles_across, n_layers, damping, dt_safety,
               tolerance, history_points, max_steps, biaxial]
    oneOf:
      - required: [wall_speed]
      - required: [inertial_number]
    properties:
      geometry_scale: {type: number, exclusiveMinimum: 0, maximum: 1, description: "(-)"}
      radius_scale: {type: number, minimum: 0.1, maximum: 10, description: "(-)"}
      min_particles_across: {type: number, minimum: 0, maximum: 1000, description: "mean diameters"}
      n_layers: {type: integer, minimum: 1, maximum: 99}
      wall_speed: {type: number, exclusiveMinimum: 0, maximum: 10, description: "m/s"}
      inertial_number: {type: number, exclusiveMinimum: 0, maximum: 0.1, description: "(-)"}
      damping: {type: number, minimum: 0, exclusiveMaximum: 1, description: "(-)"}
      dt_safety: {type: number, exclusiveMinimum: 0, maximum: 1, description: "(-)"}
      tolerance: {type: number, exclusiveMinimum: 0, maximum: 0.5, description: "(-)"}
      layer_tolerance: {type: number, exclusiveMinimum: 0, maximum: 0.5, description: "(-)"}
      deposition_damping: {type: number, minimum: 0, exclusiveMaximum: 1, description: "the deposition's damping (default: damping) (-)"}
      deposition_tolerance: {type: number, exclusiveMinimum: 0, maximum: 0.5, description: "the deposition's final tolerance (default: tolerance) (-)"}
      deposition_shear_stiffness: {enum: [configured, zero], description: "zero: ks = 0 while the deposition is frictionless, restored by the wall run (default: configured)"}
      wall_run_body_order: {enum: [as_deposited, strips], description: "strips: the wall run re-creates the discs in strips across x before friction is set (default: as_deposited)"}
      deposition_body_order: {enum: [as_deposited, strips], description: "strips: the deposition re-creates the discs in strips across x between its phases (default: as_deposited)"}
      cloud_solid_fraction: {type: number, minimum: 0.05, maximum: 0.5, description: "(-)"}
      history_points: {type: integer, minimum: 2, maximum: 100000}
      max_steps: {type: integer, minimum: 1000, maximum: 10000000000}
      sync_every_particle_steps: {type: number, minimum: 1000, maximum: 10000000000000, description: "particle-steps"}
      seeds: {$ref: "#/$defs/wall_seeds", description: "deposit seeds of every wall scene at this level (default: dem.seeds)"}
      deposit_cut: {type: boolean, default: false, description: "cut the narrower fills of a seed from its widest deposit of the same particles"}
      biaxial:
        type: object
        additionalProperties: false
        required: [width, height, inertial_number, axial_strain_max, output_points]
        properties:
          width: {type: number, exclusiveMinimum: 0, maximum: 100, description: "m"}
          height: {type: number, exclusiveMinimum: 0, maximum: 100, description: "m"}
          inertial_number: {type: number, exclusiveMinimum: 0, maximum: 0.1, description: "(-)"}
          axial_strain_max: {type: number, exclusiveMinimum: 0, maximum: 0.5, description: "(-)"}
          output_points: {type: integer, minimum: 2, maximum: 100000}
          seeds: {type: array, minItems: 1, uniqueItems: true, items: {type: integer, minimum: 0, maximum: 20000000}, description: "seeds of the biaxial tests at this level (default: calibration.seeds)"}
          sigma_3_tolerance: {type: number, exclusiveMinimum: 0, maximum: 1, description: "largest relative deviation of sigma_3 during loading (default: the biaxial spec's)"}
          peak_hold_strain: {type: number, minimum: 0, exclusiveMaximum: 0.5, description: "the loading ends this much axial strain beyond the peak (0: at axial_strain_max; no residual when it ends earlier)"}
          peak_drop: {type: number, minimum: 0, exclusiveMaximum: 1, description: "with peak_hold_strain: and only once q/p has fallen this fraction below the peak"}
  range:
    type: object
    additionalProperties: false
    required: [from, to, points]
    properties:
      from: {type: number}
      to: {type: number}
      points: {type: integer, minimum: 2, maximum: 10000}

properties:
  yade_python:
    type: string
    minLength: 1
    default: /usr/bin/python3
    description: "the Python interpreter that imports YADE (Debian's python3 with the yade package)"
  analytic:
    type: object
    additionalProperties: false
    required: [cases, study, sweeps, location, table2_widths]
    properties:
      profile_points: {type: integer, minimum: 11, maximum: 100000, default: 201}
      cases:
        type: object
        minProperties: 1
        propertyNames: {pattern: "^[A-Za-z][A-Za-z0-9_]*$"}
        additionalProperties:
          type: object
          additionalProperties: false
          required: [figure, source, H, b, gamma, phi, delta]
          properties:
            figure: {type: integer, minimum: 1, maximum: 99}
            source: {type: string}
            H: {$ref: "#/$defs/height"}
            b: {$ref: "#/$defs/width"}
            gamma: {$ref: "#/$defs/unit_weight"}
            phi: {$ref: "#/$defs/friction_angle"}
            delta: {$ref: "#/$defs/wall_friction_angle"}
            q: {$ref: "#/$defs/surcharge", default: 0.0}
      study: {$ref: "#/$defs/parameters"}
      sweeps:
        type: object
        additionalProperties: false
        required: [width, phi, delta]
        properties:
          width: {type: array, minItems: 1, items: {$ref: "#/$defs/width"}}
          phi: {type: array, minItems: 1, items: {$ref: "#/$defs/friction_angle"}}
          delta: {type: array, minItems: 1, items: {$ref: "#/$defs/wall_friction_angle"}}
      location:
        type: object
        additionalProperties: false
        required: [phi, delta]
        properties:
          phi: {$ref: "#/$defs/range"}
          delta: {$ref: "#/$defs/range"}
      table2_widths: {type: array, minItems: 1, items: {$ref: "#/$defs/width"}}
  fidelity: {type: string, pattern: "^[A-Za-z][A-Za-z0-9_-]*$"}
  dem:
    type: object
    additionalProperties: false
    required: [geometry, material, loading, seeds, scenes, figures, fidelities]
    properties:
      geometry:
        type: object
        additionalProperties: false
        required: [H, cushion]
        properties:
          H: {type: number, exclusiveMinimum: 0, maximum: 50, description: "m"}
          cushion: {type: number, exclusiveMinimum: 0, maximum: 10, description: "m"}
      material:
        type: object
        additionalProperties: false
        required: [gamma, radius_min, radius_max, kn_particle, ks_particle, kn_wall, ks_wall,
                   mu_wall, mu_deposit]
        properties:
          gamma: {type: number, minimum: 1, maximum: 30, description: "kN/m3"}
          radius_min: {type: number, exclusiveMinimum: 0, maximum: 1, description: "m"}
          radius_max: {type: number, exclusiveMinimum: 0, maximum: 1, description: "m"}
          kn_particle: {type: number, exclusiveMinimum: 0, maximum: 1.0e+12, description: "N/m"}
          ks_particle: {type: number, exclusiveMinimum: 0, maximum: 1.0e+12, description: "N/m"}
          kn_wall: {type: number, exclusiveMinimum: 0, maximum: 1.0e+13, description: "N/m"}
          ks_wall: {type: number, exclusiveMinimum: 0, maximum: 1.0e+13, description: "N/m"}
          mu_wall: {type: number, minimum: 0, maximum: 10, description: "(-)"}
          mu_deposit: {type: number, minimum: 0, maximum: 10, description: "(-)"}
      loading:
        type: object
        additionalProperties: false
        required: [zones, stops]
        properties:
          zones: {type: integer, minimum: 1, maximum: 1000}
          stops:
            type: object
            additionalProperties: false
            required: [paper, plateau]
            properties:
              paper: {type: number, exclusiveMinimum: 0, maximum: 0.1, description: "fraction of H"}
              plateau: {type: number, exclusiveMinimum: 0, maximum: 0.1, description: "fraction of H"}
      seeds: {$ref: "#/$defs/wall_seeds"}
      scenes:
        type: object
        propertyNames: {pattern: "^[A-Za-z][A-Za-z0-9_]*$"}
        additionalProperties:
          type: object
          additionalProperties: false
          required: [b]
          oneOf:
            - required: [mu_s]
            - required: [phi]
          properties:
            b: {type: number, minimum: 0.1, maximum: 20, description: "m"}
            mu_s: {type: number, minimum: 0, maximum: 10, description: "(-)"}
            phi: {$ref: "#/$defs/friction_angle"}
            seed: {type: integer, minimum: 0, maximum: 20000000}
      figures:
        type: object
        additionalProperties: false
        required: [model_scene, profile_scene, profile_phi, profile_delta, width_scenes, phi_scenes]
        properties:
          width_scenes: {type: array, minItems: 1, items: {type: string}}
          phi_scenes: {type: array, minItems: 1, items: {type: string}}
          model_scene: {type: string}
          profile_scene: {type: string}
          profile_phi: {$ref: "#/$defs/friction_angle"}
          profile_delta: {$ref: "#/$defs/wall_friction_angle"}
      fidelities:
        type: object
        required: [smoke]
        propertyNames: {pattern: "^[A-Za-z][A-Za-z0-9_]*$"}
        additionalProperties: {$ref: "#/$defs/fidelity_level"}
  slip:
    type: object
    additionalProperties: false
    required: [threshold]
    properties:
      threshold: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 2, description: "of the wall displacement"}
      bootstrap: {type: integer, minimum: 0, maximum: 10000, default: 100}
      seed: {type: integer, minimum: 0, maximum: 2147483647, default: 0}
  calibration:
    type: object
    additionalProperties: false
    required: [basis, mu_s, pressures, seeds, check_mu_s]
    properties:
      basis: {enum: [peak, residual]}
      mu_s: {type: array, minItems: 2, uniqueItems: true, items: {type: number, minimum: 0, maximum: 10}}
      pressures: {type: array, minItems: 1, uniqueItems: true, items: {type: number, exclusiveMinimum: 0, maximum: 100000, description: "kPa"}}
      seeds: {type: array, minItems: 1, uniqueItems: true, items: {type: integer, minimum: 0, maximum: 20000000}}
      check_mu_s: {type: number, minimum: 0, maximum: 10}
  fidelity_study:
    type: object
    additionalProperties: false
    required: [reference_point, points]
    properties:
      include_in_report: {type: boolean, default: false}
      reference_scene:
        type: object
        additionalProperties: false
        required: [b, mu_s]
        default: {b: 2.0, mu_s: 0.5}
        properties:
          b: {type: number, minimum: 0.1, maximum: 20, description: "m"}
          mu_s: {type: number, minimum: 0, maximum: 10, description: "(-)"}
      seeds: {type: array, minItems: 1, uniqueItems: true, default: [1, 2, 3], items: {type: integer, minimum: 0, maximum: 20000000}}
      stops: {type: array, minItems: 1, uniqueItems: true, default: [plateau], items: {enum: [paper, plateau]}}
      rankine_phi:
        default: null
        oneOf:
          - {$ref: "#/$defs/friction_angle"}
          - {type: "null"}
      reference_point: {type: string}
      points:
        type: object
        minProperties: 1
        propertyNames: {pattern: "^[a-z][a-z0-9]*$"}
        additionalProperties:
          type: object
          additionalProperties: false
          required: [base]
          properties:
            base: {type: string}
            seeds: {type: array, minItems: 1, uniqueItems: true, items: {type: integer, minimum: 0, maximum: 20000000}}
            overrides:
              type: object
              default: {}
              additionalProperties: false
              properties:
                radius_scale: {type: number, minimum: 0.1, maximum: 10, description: "(-)"}
                min_particles_across: {type: number, minimum: 0, maximum: 1000, description: "mean diameters"}
                n_layers: {type: integer, minimum: 1, maximum: 99}
                wall_speed: {type: number, exclusiveMinimum: 0, maximum: 10, description: "m/s"}
                inertial_number: {type: number, exclusiveMinimum: 0, maximum: 0.1, description: "(-)"}
                damping: {type: number, minimum: 0, exclusiveMaximum: 1, description: "(-)"}
                dt_safety: {type: number, exclusiveMinimum: 0, maximum: 1, description: "(-)"}
                tolerance: {type: number, exclusiveMinimum: 0, maximum: 0.5, description: "(-)"}
                layer_tolerance: {type: number, exclusiveMinimum: 0, maximum: 0.5, description: "(-)"}
                deposition_damping: {type: number, minimum: 0, exclusiveMaximum: 1, description: "(-)"}
                deposition_tolerance: {type: number, exclusiveMinimum: 0, maximum: 0.5, description: "(-)"}
                deposition_shear_stiffness: {enum: [configured, zero]}
                wall_run_body_order: {enum: [as_deposited, strips]}
                deposition_body_order: {enum: [as_deposited, strips]}
                cloud_solid_fraction: {type: number, minimum: 0.05, maximum: 0.5, description: "(-)"}
                history_points: {type: integer, minimum: 2, maximum: 100000}
                max_steps: {type: integer, minimum: 1000, maximum: 10000000000}

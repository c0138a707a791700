$schema: "https://json-schema.org/draft/2020-12/schema"
description: Configuration of the narrow-backfill workflow (config/README.md documents every key).
type: object
additionalProperties: false
required: [analytic]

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
  range:
    type: object
    additionalProperties: false
    required: [from, to, points]
    properties:
      from: {type: number}
      to: {type: number}
      points: {type: integer, minimum: 2, maximum: 10000}

properties:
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

$schema: "https://json-schema.org/draft/2020-12/schema"
description: >
  The sections of a dataset variant (config/variants/<name>.yaml), checked on the configuration
  with the variant laid over it (gearlib.core.variants.variant_config). No defaults: a variant
  states every key of its own sections (config/config.yaml holds none of them); any other section
  it omits is the configuration's, checked by config.schema.yaml.
type: object
required: [variant, purpose, errors, sensor, baseline]

properties:
  variant:
    type: string
    pattern: "^[a-z][a-z0-9_]*$"
    description: "the variant's name (its file name)"

  purpose:
    type: string
    description: "what the variant's dataset is for, in a sentence (the dataset card's variants table)"

  errors:
    type: object
    additionalProperties: false
    description: "manufacturing errors of the gears (gearlib.physics.gear_errors)"
    required: [model]
    properties:
      model:
        type: string
        enum: [ideal, iso1328]
        description: "ideal: one offset per pinion tooth, a perfect gear; iso1328: both gears at a flank tolerance class"
      tooth_error_std_m: {type: number, minimum: 0, maximum: 1.0e-4,
                          description: "ideal model: std of each pinion tooth's offset [m]"}
      grade: {type: integer, minimum: 1, maximum: 11,
              description: "iso1328 model: ISO 1328-1:2013 flank tolerance class"}
      tolerance_sigmas: {type: number, minimum: 1, maximum: 6,
                         description: "iso1328 model: standard deviations each tolerance lies from zero"}
    allOf:
      - if: {properties: {model: {const: ideal}}}
        then: {required: [tooth_error_std_m]}
      - if: {properties: {model: {const: iso1328}}, required: [model]}
        then: {required: [grade, tolerance_sigmas]}

  sensor:
    description: "the path to the sensor (gearlib.sensors.path); false and null: off"
    type: object
    additionalProperties: false
    required: [tachometer, housing, adc]
    properties:
      tachometer: {type: boolean,
                   description: "tacho channel (one pulse per pinion revolution) and TSA driven by its pulses"}
      housing:
        description: "null, or the housing path: acc_housing from the listed bearings' forces through 1-2 resonances"
        oneOf:
          - type: "null"
          - type: object
            additionalProperties: false
            required: [bearings, resonances]
            properties:
              bearings: {type: array, minItems: 1, uniqueItems: true, items: {enum: [1, 3, 4, 6]},
                         description: "bearing stations whose forces drive the housing modes"}
              resonances:
                type: array
                minItems: 1
                maxItems: 2
                items:
                  type: object
                  additionalProperties: false
                  required: [natural_frequency_hz, damping_ratio, modal_mass_kg]
                  properties:
                    natural_frequency_hz: {type: number, exclusiveMinimum: 0,
                                           description: "f_n [Hz], below simulation.fs_hz / 2 (checked with it)"}
                    damping_ratio: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 1, description: "zeta"}
                    modal_mass_kg: {type: number, exclusiveMinimum: 0, maximum: 1.0e+4, description: "m [kg]"}
      adc:
        description: "null, or quantisation after the noise: bits and the full scale of each channel quantised"
        oneOf:
          - type: "null"
          - type: object
            additionalProperties: false
            required: [bits, range]
            properties:
              bits: {type: integer, minimum: 2, maximum: 32, description: "resolution [bit]"}
              range:
                type: object
                minProperties: 1
                additionalProperties: {type: number, exclusiveMinimum: 0}
                description: "{channel: R}: input span [-R, R] in the channel's unit"
              overrange: {enum: [refuse, clip],
                          description: "a sample beyond the span: refuse (an error; the default) or clip (held at the
                            rail and counted in adc_clipped_samples)"}

  baseline:
    type: object
    additionalProperties: false
    description: "baseline-relative detection: a healthy baseline record per specimen and operating point"
    required: [enabled]
    properties:
      enabled: {type: boolean,
                description: "record the baselines (rules baseline_<j>) and add the baseline-relative features
                  (gearlib.signals.features.BASELINE_FEATURE_NAMES) to every run of the variant"}

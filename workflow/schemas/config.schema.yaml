$schema: "https://json-schema.org/draft/2020-12/schema"
description: >
  gearlib workflow configuration (config/config.yaml, optionally overlaid by --configfile).
  SI units unless the key's name says otherwise. Ranges match gearlib.core.parameters' checks.
  No defaults here: config/config.yaml holds every key and is the one place of defaults (a file
  laid over it changes only the keys it gives, and a list, such as benchmark.experiments, whole).
  gearlib.core.parameters.validate_config checks the merged configuration against this schema for
  the library and the command line (load_config) and for the workflow (Snakefile) alike.
type: object

$defs:
  detection:
    type: object
    additionalProperties: false
    description: "detectors alarming at a fixed false-alarm rate, and their POD (gearlib.ml.detection);
                  names are checked again against the dataset's features by gearlib.ml.config.DetectionConfig"
    properties:
      false_alarm_rates: {type: array, minItems: 1, uniqueItems: true,
                          items: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 0.5},
                          description: "target false-alarm rates; thresholds set on healthy training runs"}
      indicators: {type: array, minItems: 1, items: {type: string},
                   description: "condition indicators: one threshold detector per indicator and channel,
                                 and the inputs of the multivariate detectors"}
      one_class: {type: array, uniqueItems: true,
                  items: {enum: [mahalanobis, isolation_forest, one_class_svm, elliptic_envelope]}}
      one_class_channel_sets: {type: array, minItems: 1, items: {type: string},
                               description: "all, each, or channel names"}
      supervised: {type: array, uniqueItems: true,
                   items: {enum: [linear, knn, svm_rbf, random_forest, hist_gb, spectrum_linear, minirocket]},
                   description: "classifiers thresholded at the same false-alarm rates"}
      baselines: {type: array, minItems: 1, uniqueItems: true, items: {enum: [global, condition]},
                  description: "global = features as given; condition = relative to the healthy
                                training baseline of the same torque and speed"}
      pod_link: {enum: [logit, probit]}
      pod_scale: {enum: [log, linear], description: "POD in ln(depth) or depth"}
      reference: {type: array, minItems: 2, maxItems: 2, items: {type: string},
                  description: "[indicator, channel]: the textbook detector reported beside the best"}
      minirocket_kernels: {type: integer, minimum: 84, maximum: 100000,
                           description: "MiniRocket features of the minirocket detector (a multiple of 84)"}
      folds: {type: array, minItems: 1, uniqueItems: true, items: {enum: [group_by_run, leave_one_specimen_out]},
              description: "outer folds: by run, or one specimen (a whole gear pair) held out"}
      feature_sets: {type: array, minItems: 1, uniqueItems: true, items: {enum: [standard, specimen_baseline]},
                     description: "standard = each window alone; specimen_baseline = with the features
                                   relative to the specimen's own baseline record (variants with baseline.enabled)"}
      baseline_indicators: {type: array, items: {type: string},
                            description: "baseline-relative features (gearlib.signals.features.BASELINE_FEATURE_NAMES)
                                          the healthy-only detectors of the specimen_baseline set use in
                                          place of indicators"}
      baselines_with_specimen: {type: array, minItems: 1, uniqueItems: true, items: {enum: [global, condition]},
                                description: "the baselines (normalisations) run with the specimen_baseline set"}
  positive:
    type: number
    exclusiveMinimum: 0
  non_negative:
    type: number
    minimum: 0
  shaft:
    type: object
    additionalProperties: false
    properties:
      bending_stiffness_N_per_m: {$ref: "#/$defs/positive", description: "k_sp / k_sg [N/m]"}
      bending_damping_N_s_per_m: {$ref: "#/$defs/non_negative", description: "c_sp / c_sg [N·s/m]"}
      torsional_stiffness_N_m_per_rad: {$ref: "#/$defs/positive", description: "k_tp / k_tg [N·m/rad]"}
      torsional_damping_N_m_s_per_rad: {$ref: "#/$defs/non_negative", description: "c_tp / c_tg [N·m·s/rad]"}
      bearing_stiffness_N_per_m: {$ref: "#/$defs/positive", description: "k_bp / k_bg [N/m]"}
      bearing_damping_N_s_per_m: {$ref: "#/$defs/non_negative", description: "c_bp / c_bg [N·s/m]"}
    required:
      - bending_stiffness_N_per_m
      - bending_damping_N_s_per_m
      - torsional_stiffness_N_m_per_rad
      - torsional_damping_N_m_s_per_rad
      - bearing_stiffness_N_per_m
      - bearing_damping_N_s_per_m
  benchmark_model:
    enum: [dummy, linear, knn, svm_rbf, random_forest, hist_gb, spectrum_linear]
  benchmark_protocol:
    enum: [group_by_run, random_window, leave_one_speed_out, leave_one_load_out, train_clean_test_noisy,
           leave_one_specimen_out]
  benchmark_grids:
    type: object
    propertyNames: {$ref: "#/$defs/benchmark_model"}
    patternProperties:
      "^.*$":
        type: object
        additionalProperties: {type: array, minItems: 1}
  six_positive:
    type: array
    items: {$ref: "#/$defs/positive"}
    minItems: 6
    maxItems: 6

properties:
  gear_pair:
    type: object
    additionalProperties: false
    properties:
      module_m: {type: number, exclusiveMinimum: 0, maximum: 1, description: "module m [m]"}
      teeth_pinion: {type: integer, minimum: 5, description: "z1"}
      teeth_gear: {type: integer, minimum: 5, description: "z2"}
      pressure_angle_deg: {type: number, minimum: 10, maximum: 35, description: "alpha_0 [deg]"}
      addendum_coefficient: {type: number, exclusiveMinimum: 0, maximum: 2, description: "h_a*"}
      dedendum_coefficient: {type: number, exclusiveMinimum: 0, maximum: 2.5, description: "h_f*"}
      tooth_width_m: {type: number, exclusiveMinimum: 0, maximum: 1, description: "L [m]"}
      youngs_modulus_Pa: {$ref: "#/$defs/positive", description: "E [Pa]"}
      poisson_ratio: {type: number, minimum: 0, exclusiveMaximum: 0.5, description: "nu"}
      backlash_m: {type: number, minimum: 0, maximum: 1.0e-3, description: "b_n [m]"}
      mean_mesh_stiffness_N_per_m: {$ref: "#/$defs/positive", description: "k_m0 [N/m]"}
      mesh_damping_N_s_per_m: {$ref: "#/$defs/non_negative", description: "c_m [N·s/m]"}
    required: [module_m, teeth_pinion, teeth_gear, pressure_angle_deg, addendum_coefficient,
               dedendum_coefficient, tooth_width_m, youngs_modulus_Pa, poisson_ratio, backlash_m,
               mean_mesh_stiffness_N_per_m, mesh_damping_N_s_per_m]

  crack:
    type: object
    additionalProperties: false
    properties:
      angle_deg: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 90,
                  description: "crack angle alpha [deg]"}
      g_reading: {type: string, enum: [half_thickness, crack_tip],
                  description: "placement of the crack's point g (gearlib.physics.crack)"}

  disks:
    type: object
    additionalProperties: false
    properties:
      mass_kg: {$ref: "#/$defs/six_positive", description: "m_1..m_6 [kg]"}
      inertia_kg_m2: {$ref: "#/$defs/six_positive", description: "I_1..I_6 [kg·m²]"}
    required: [mass_kg, inertia_kg_m2]

  pinion_shaft: {$ref: "#/$defs/shaft"}
  gear_shaft: {$ref: "#/$defs/shaft"}

  operating_point:
    type: object
    additionalProperties: false
    properties:
      input_torque_Nm: {type: number, exclusiveMinimum: 0, maximum: 10000,
                        description: "T_p [N·m]"}
      speed_rpm: {type: number, exclusiveMinimum: 0, maximum: 30000,
                  description: "pinion speed n_p [rpm]"}

  stiffness:
    type: object
    additionalProperties: false
    properties:
      positions_per_revolution: {type: integer, minimum: 36, maximum: 360000,
                                 description: "pinion-angle samples per revolution (a multiple of z1)"}
      bore_radius_pinion_m: {type: number, exclusiveMinimum: 0, maximum: 1,
                             description: "bore radius r_int of the pinion body [m]"}
      bore_radius_gear_m: {type: number, exclusiveMinimum: 0, maximum: 1,
                           description: "bore radius r_int of the gear body [m]"}
      quadrature_nodes: {type: integer, minimum: 2, maximum: 200,
                         description: "Gauss-Legendre nodes per smooth piece of the tooth"}
      method: {type: string, enum: [pem, fem],
               description: "crack model of the cracked pair: pem (the paper's narrowed section) or fem
                             (the healthy PEM pair plus the finite-element added compliance, gearlib.physics.fem)"}

  fem:
    type: object
    additionalProperties: false
    description: "finite-element crack model (gearlib.physics.fem)"
    properties:
      teeth_each_side: {type: integer, minimum: 1, maximum: 4,
                        description: "healthy teeth on each side of the cracked tooth in the sector"}
      size_far_m: {type: number, minimum: 1.0e-7, maximum: 1.0e-2,
                   description: "element size away from the flank and the crack [m]"}
      size_flank_m: {type: number, minimum: 1.0e-7, maximum: 1.0e-2,
                     description: "element size on the loaded flank [m]"}
      size_crack_m: {type: number, minimum: 1.0e-7, maximum: 1.0e-2,
                     description: "element size along the crack faces [m]"}
      size_crack_tip_m: {type: number, minimum: 1.0e-7, maximum: 1.0e-2,
                         description: "element size at the crack tip [m]"}
      crack_face_friction:
        oneOf: [{type: number, minimum: 0, maximum: 100}, {type: string, enum: [stuck]}]
        description: "Coulomb coefficient of the crack faces (0 frictionless), or stuck (no slip where closed)"
      path_samples: {type: integer, minimum: 2, maximum: 2000,
                     description: "load positions spread evenly over the path of contact"}
      mouth_samples: {type: integer, minimum: 0, maximum: 2000,
                      description: "extra load positions near the pitch point (the crack mouth)"}
      mouth_window_m: {type: number, minimum: 0, maximum: 1.0e-2,
                       description: "half-width of that window along the path [m]"}
      contact_iterations: {type: integer, minimum: 1, maximum: 1000,
                           description: "largest number of friction fixed-point iterations"}

  simulation:
    type: object
    additionalProperties: false
    properties:
      fs_hz: {type: number, minimum: 1000, maximum: 1000000,
              description: "output sampling rate [Hz]"}
      duration_s: {type: number, exclusiveMinimum: 0, maximum: 100,
                   description: "recorded duration after the transient [s] (the workflow derives
                                 it from features.revolutions_per_window * windows_per_run)"}
      transient_s: {type: number, minimum: 0, maximum: 100,
                    description: "discarded start-up [s]"}
      step_safety: {type: number, exclusiveMinimum: 0, maximum: 1,
                    description: "fraction of the RK4 stability limit used for the step"}
      periodic_rtol: {type: number, exclusiveMinimum: 0, maximum: 1,
                      description: "largest periodicity error (fraction of a channel's std) at which a
                                    record repeats its period instead of being integrated in full"}
      mesh_angle: {enum: [nominal, actual],
                   description: "pinion angle at which the mesh stiffness and static error are read"}
      speed_profile:
        type: object
        additionalProperties: false
        description: "the drive's nominal speed n(t) from the start of the transient; n(0) is the run's speed_rpm"
        properties:
          kind: {enum: [constant, ramp, sinusoidal, table]}
          end_rpm: {type: [number, "null"], minimum: 0, maximum: 100000,
                    description: "ramp: the speed after the ramp [rpm]"}
          start_s: {type: [number, "null"], minimum: 0, maximum: 10000,
                    description: "ramp: its start [s]"}
          ramp_s: {type: [number, "null"], exclusiveMinimum: 0, maximum: 10000,
                   description: "ramp: its length [s]"}
          amplitude_rpm: {type: [number, "null"], minimum: 0, maximum: 100000,
                          description: "sinusoidal: the speed fluctuation's amplitude [rpm], at most speed_rpm"}
          frequency_hz: {type: [number, "null"], exclusiveMinimum: 0, maximum: 10000,
                         description: "sinusoidal: its frequency [Hz]"}
          file: {type: [string, "null"],
                 description: "table: a CSV file with columns time_s [s] and speed_rpm [rpm]"}
      load_torque:
        type: object
        additionalProperties: false
        description: "the load torque T_e(t) = T_e0 (1 + r(t)) on the gear shaft"
        properties:
          kind: {enum: [constant, random]}
          rms_fraction: {type: [number, "null"], minimum: 0, maximum: 0.225,
                         description: "random: rms of r, a fraction of the mean load T_e0 [1]"}
          bandwidth_hz: {type: [number, "null"], exclusiveMinimum: 0, maximum: 100000,
                         description: "random: edge of r's flat power spectral density [Hz]"}

  drive:
    type: object
    additionalProperties: false
    description: "the drive's speed loop (gearlib.dynamics.drive)"
    properties:
      speed_loop_bandwidth_hz: {type: number, minimum: 0, maximum: 50,
                                description: "crossover f_c of the PI speed loop [Hz]; 0 is the ideal drive"}

  grid:
    type: object
    additionalProperties: false
    description: "explicit grid values (they become file names)"
    properties:
      crack_depth_mm:
        type: array
        minItems: 1
        uniqueItems: true
        items: {type: number, minimum: 0, maximum: 2.0}
        description: "crack depths q [mm]; 0 is the healthy pinion"
      input_torque_Nm:
        type: array
        minItems: 1
        uniqueItems: true
        items: {type: number, exclusiveMinimum: 0, maximum: 10000}
        description: "input torques T_p [N·m]; load torque T_e = T_p z2 / z1"
      speed_rpm:
        type: array
        minItems: 1
        uniqueItems: true
        items: {type: number, minimum: 60, maximum: 30000}
        description: "pinion speeds n_p [rpm]"
      profiles:
        type: [object, "null"]
        description: "profile points: named speed profiles n(t) run beside the constant speeds
          (gearlib.dynamics.profile_points); empty or absent: none"
        propertyNames: {pattern: "^[a-z][a-z0-9_]*$", not: {const: constant}}
        additionalProperties:
          type: [object, "null"]
          description: "a profile point, or null to drop one a file below set"
          additionalProperties: false
          required: [kind, speed_rpm]
          properties:
            kind: {enum: [ramp, sinusoidal]}
            speed_rpm: {type: number, minimum: 60, maximum: 30000,
                        description: "n(0) [rpm], the runs' speed_rpm"}
            end_rpm: {type: number, minimum: 0, maximum: 100000, description: "ramp: the speed after the ramp [rpm]"}
            start_s: {type: number, minimum: 0, maximum: 10000, description: "ramp: its start [s] from the transient's"}
            ramp_s: {type: number, exclusiveMinimum: 0, maximum: 10000, description: "ramp: its length [s]"}
            amplitude_rpm: {type: number, minimum: 0, maximum: 100000,
                            description: "sinusoidal: the fluctuation's amplitude [rpm], at most speed_rpm"}
            frequency_hz: {type: number, exclusiveMinimum: 0, maximum: 10000,
                           description: "sinusoidal: its frequency [Hz]"}
            load_torque:
              type: object
              additionalProperties: false
              description: "the point's load torque T_e(t) = T_e0 (1 + r(t)) (gearlib.dynamics.load_torque); absent:
                constant. A random one needs drive.speed_loop_bandwidth_hz > 0"
              properties:
                kind: {enum: [constant, random]}
                rms_fraction: {type: [number, "null"], minimum: 0, maximum: 0.225,
                               description: "random: rms of r, a fraction of the mean load T_e0 [1]"}
                bandwidth_hz: {type: [number, "null"], exclusiveMinimum: 0, maximum: 100000,
                               description: "random: edge of r's flat power spectral density [Hz]"}
      profile_torques_Nm:
        type: array
        uniqueItems: true
        items: {type: number, exclusiveMinimum: 0, maximum: 10000}
        description: "input torques T_p [N·m] of every profile point; empty: no profile point runs"

  seed:
    type: integer
    minimum: 0
    maximum: 4294967295
    description: "root seed of every random draw"

  variants:
    type: array
    minItems: 1
    uniqueItems: true
    items: {type: string, pattern: "^[a-z][a-z0-9_]*$"}
    description: "the dataset variants to build, each config/variants/<name>.yaml"

  specimens:
    type: object
    additionalProperties: false
    properties:
      count: {type: integer, minimum: 1, maximum: 1000,
              description: "specimens (gear pairs) of each variant"}
      stiffness_scatter_rel: {type: number, minimum: 0, maximum: 0.5,
                              description: "log-normal sigma of shaft/bearing stiffness factors"}
      damping_scatter_rel: {type: number, minimum: 0, maximum: 0.5,
                            description: "log-normal sigma of shaft/bearing damping factors"}
      torque_scatter_rel: {type: number, minimum: 0, maximum: 0.2,
                           description: "relative std of the input torque around the grid value (per run)"}

  features:
    type: object
    additionalProperties: false
    properties:
      record_revolutions: {type: integer, minimum: 1, maximum: 10000,
                           description: "whole pinion revolutions each run records after the transient"}
      record_channels:
        type: array
        minItems: 1
        uniqueItems: true
        items: {enum: [acc_y1, acc_y3, acc_y4, acc_y6, acc_y2, acc_y5, dte, mesh_force, acc_housing]}
        description: "channels of the record-level table (those of them a variant records)"
      revolutions_per_window: {type: integer, minimum: 1, maximum: 100,
                               description: "whole pinion revolutions per window"}
      windows_per_run: {type: integer, minimum: 1, maximum: 1000,
                        description: "windows published per run, the record's first (at most
                                      record_revolutions / revolutions_per_window)"}

  noise:
    type: object
    additionalProperties: false
    required: [model, snr_db, floor]
    description: "sensor noise (gearlib.signals.noise); its levels are the tables' noise_level"
    properties:
      model: {enum: [snr, floor],
              description: "snr: white noise at an SNR against each channel's variance; floor: sensor
                            noise in physical units, independent of the signal"}
      snr_db:
        type: array
        minItems: 1
        uniqueItems: true
        items: {type: number, minimum: -20, maximum: 100}
        description: "snr: the levels, signal-to-noise ratio [dB] (finite values only)"
      floor:
        type: object
        additionalProperties: false
        required: [accelerometer_density_ug_per_rthz, encoder_counts_per_revolution, mesh_force_N,
                   background_m_per_s2]
        properties:
          accelerometer_density_ug_per_rthz:
            type: array
            minItems: 1
            uniqueItems: true
            items: {type: number, exclusiveMinimum: 0, maximum: 10000}
            description: "floor: the levels, the accelerometers' noise density [ug/sqrt(Hz)] over 0..fs/2"
          encoder_counts_per_revolution: {type: number, minimum: 1, maximum: 1.0e+12,
                                          description: "floor: counts of each shaft's angle encoder (dte)"}
          mesh_force_N: {type: number, minimum: 0, maximum: 1.0e+6,
                         description: "floor: rms of the mesh force's noise [N]"}
          background_m_per_s2: {type: number, minimum: 0, maximum: 1.0e+4,
                                description: "floor: broadband background rms on every accelerometer [m/s^2]"}

  dataset:
    type: object
    additionalProperties: false
    properties:
      name: {type: string, pattern: "^[a-z0-9._-]+$",
             description: "Frictionless package name"}
      title: {type: string}
      license: {type: string, enum: [CC-BY-4.0]}
      window_dtype: {type: string, enum: [float32, float64],
                     description: "storage type of the raw windows"}

  jobs:
    type: object
    additionalProperties: false
    description: "how the simulate stage is cut into jobs (gearlib.data.jobs.job_chunks)"
    properties:
      runs_per_job: {type: integer, minimum: 1, maximum: 100000,
                     description: "the most runs of one job: a variant and crack depth's (or fault case's) runs are
                       split into the fewest jobs of at most this many, of even size"}

  faults:
    type: [object, "null"]
    additionalProperties: false
    description: "tooth faults besides the pitch crack, on pinion tooth 0 (gearlib.physics.faults); limits that
      depend on the geometry are checked by gearlib.physics.faults.fault_cases; null: none"
    properties:
      tip_chip:
        type: object
        additionalProperties: false
        required: [depth_mm, width_fraction]
        properties:
          depth_mm: {type: array, minItems: 1, uniqueItems: true, items: {type: number, exclusiveMinimum: 0},
                     description: "severities: radial depth h_chip of the removed tip [mm]"}
          width_fraction: {type: number, exclusiveMinimum: 0, maximum: 1,
                           description: "w_chip / L, the face width the chip covers"}
      spall:
        type: object
        additionalProperties: false
        required: [length_mm, start_radius_mm, width_fraction]
        properties:
          length_mm: {type: array, minItems: 1, uniqueItems: true, items: {type: number, exclusiveMinimum: 0},
                      description: "severities: the pit's extent l up the profile [mm]"}
          start_radius_mm: {type: number, exclusiveMinimum: 0, description: "radius r_s of the pit's lower edge [mm]"}
          width_fraction: {type: number, exclusiveMinimum: 0, maximum: 1,
                           description: "w_spall / L, the face width the pit covers"}
      root_crack:
        type: object
        additionalProperties: false
        required: [depth_mm, angle_deg, width_fraction]
        properties:
          depth_mm: {type: array, minItems: 1, uniqueItems: true, items: {type: number, exclusiveMinimum: 0},
                     description: "severities: crack depth q from the root [mm]"}
          angle_deg: {type: number, exclusiveMinimum: 0, maximum: 90, description: "crack angle nu to the centreline [deg]"}
          width_fraction: {type: number, exclusiveMinimum: 0, maximum: 1,
                           description: "w / L, the face width the crack covers"}
      missing_tooth:
        type: object
        additionalProperties: false
        description: "tooth 0 missing: no parameters"

  paper:
    type: object
    additionalProperties: false
    description: "the paper's cases, run nominally (no specimen variation, no noise) for reports/paper.html"
    properties:
      crack_depth_mm:
        type: array
        minItems: 2
        uniqueItems: true
        items: {type: number, minimum: 0}
        description: "crack depths q [mm]; must include 0 (the healthy reference)"
      input_torque_Nm: {$ref: "#/$defs/positive", description: "T_p [N·m]"}
      speed_rpm: {$ref: "#/$defs/positive", description: "n_p [rpm]"}
      duration_s: {$ref: "#/$defs/positive",
                   description: "recorded length after the transient [s]"}
      channel: {type: string, pattern: "^((disp|vel|acc)_(y|theta)[1-6]|dte|mesh_force)$",
                description: "channel of the time-response and spectrum figures"}

  report:
    type: object
    additionalProperties: false
    properties:
      dataset_channel: {type: string, pattern: "^((disp|vel|acc)_(y|theta)[1-6]|dte|mesh_force)$",
                        description: "channel of the dataset report's distribution and trend figures"}
      dataset_features:
        type: array
        minItems: 1
        uniqueItems: true
        items: {type: string}
        description: "features of the dataset report's distribution and trend figures"

  benchmark:
    type: object
    additionalProperties: false
    description: "the fault-classifier benchmark (gearlib.ml.stage); grids and experiments are checked
                  again, with the allowed names, by gearlib.ml.config.BenchmarkConfig"
    properties:
      seed: {type: integer, minimum: 0, maximum: 4294967295,
             description: "random_state of every splitter and model"}
      outer_folds: {type: integer, minimum: 2, maximum: 100,
                    description: "folds of group_by_run and random_window"}
      inner_folds: {type: integer, minimum: 2, maximum: 100,
                    description: "group-by-run folds of the nested hyperparameter search"}
      spectrum_orders: {type: integer, minimum: 1, maximum: 10000,
                        description: "pinion shaft orders kept per channel by the spectrum model"}
      classifier_variant: {type: string, pattern: "^[a-z][a-z0-9_]*$",
                           description: "the dataset variant the classifier experiments and saved models use
                                         (the detection benchmark runs on every variant); one of variants"}
      grids:
        type: object
        additionalProperties: false
        description: "hyperparameter grids per model, keyed by pipeline parameter name"
        properties:
          classification: {$ref: "#/$defs/benchmark_grids"}
          regression: {$ref: "#/$defs/benchmark_grids"}
      experiments:
        type: array
        minItems: 1
        items:
          type: object
          additionalProperties: false
          required: [name, tasks, models, protocols, channel_sets, noise_levels]
          properties:
            name: {type: string}
            tasks: {type: array, minItems: 1,
                    items: {enum: [detection, severity, regression]}}
            models: {type: array, minItems: 1, items: {$ref: "#/$defs/benchmark_model"}}
            protocols: {type: array, minItems: 1, items: {$ref: "#/$defs/benchmark_protocol"}}
            channel_sets: {type: array, minItems: 1, items: {type: string},
                           description: "all, each, or channel names"}
            noise_levels: {enum: [clean, all],
                           description: "clean = the cleanest noise level only; all = each level"}
      save_models:
        type: object
        additionalProperties: false
        properties:
          tasks: {type: array, items: {enum: [detection, severity, regression]}}
          models: {type: array, items: {$ref: "#/$defs/benchmark_model"}}
      detection:
        $ref: "#/$defs/detection"
      averaging:
        $ref: "#/$defs/detection"
        description: "detection per revolutions averaged (gearlib.ml.averaging): the detection keys it
                      replaces; the record-level table has no spectra or raw windows"
      faults:
        type: object
        additionalProperties: false
        description: "the fault-type benchmark (gearlib.ml.fault_types) of a dataset with tooth faults; names
                      are checked again by gearlib.ml.config.FaultConfig"
        properties:
          models: {type: array, minItems: 1, uniqueItems: true,
                   items: {enum: [dummy, linear, knn, svm_rbf, random_forest, hist_gb]},
                   description: "fault-type classifiers and severity regressors (on the indicators: no spectra)"}
          protocols: {type: array, minItems: 1, uniqueItems: true, items: {$ref: "#/$defs/benchmark_protocol"},
                      description: "outer protocols of the fault-type classification"}
          severity_protocols: {type: array, minItems: 1, uniqueItems: true,
                               items: {$ref: "#/$defs/benchmark_protocol"},
                               description: "outer protocols of the severity regression per fault type"}
          detection_noise_levels: {enum: [clean, all],
                                   description: "detection per fault type at the cleanest noise level, or at each"}
          grids:
            type: object
            additionalProperties: false
            description: "hyperparameter grids of the fault-type benchmark's models, in place of benchmark.grids"
            properties:
              classification: {$ref: "#/$defs/benchmark_grids"}
              regression: {$ref: "#/$defs/benchmark_grids"}
          detection:
            $ref: "#/$defs/detection"
            description: "detection per fault type: the benchmark.detection keys it replaces; no spectra
                          or raw windows of the tooth faults"
      speed_shift:
        type: object
        additionalProperties: false
        description: "the cross-speed protocol (gearlib.ml.speed_shift) of a dataset with speed-profile rows; names
                      are checked again by gearlib.ml.config.SpeedShiftConfig"
        properties:
          directions: {type: array, minItems: 1, uniqueItems: true,
                       items: {enum: [constant_to_profile, profile_to_constant]},
                       description: "train domain to test domain"}
          feature_groups:
            type: object
            additionalProperties: false
            minProperties: 1
            description: "feature group -> its features (gearlib.signals.features.FEATURE_NAMES)"
            properties:
              order_tracked: {type: array, minItems: 1, uniqueItems: true, items: {type: string},
                              description: "indicators of the time-synchronous average"}
              time_domain: {type: array, minItems: 1, uniqueItems: true, items: {type: string},
                            description: "statistics of the raw window"}
          tasks: {type: array, minItems: 1, uniqueItems: true, items: {enum: [severity, fault_type]},
                  description: "the crack-depth classes and the fault type"}
          models: {type: array, minItems: 1, uniqueItems: true,
                   items: {enum: [dummy, linear, knn, svm_rbf, random_forest, hist_gb]},
                   description: "classifiers (on the indicators: no spectra)"}
          grids:
            type: object
            additionalProperties: false
            description: "hyperparameter grids of the protocol's classifiers, in place of benchmark.grids"
            properties:
              classification: {$ref: "#/$defs/benchmark_grids"}
          detection:
            $ref: "#/$defs/detection"
            description: "the benchmark.detection keys it replaces; no spectra or raw windows"

required: [gear_pair, crack, disks, pinion_shaft, gear_shaft, stiffness, simulation]

# Tiny grid for CI: the whole workflow (dataset, benchmark, reports) in a couple of minutes.
# Laid over config/config.yaml: snakemake --cores 2 --configfile config/test.yaml
grid:
  crack_depth_mm: [0.0, 0.5, 1.1]
  input_torque_Nm: [20.0, 60.0]
  speed_rpm: [1000.0, 1500.0]
  # One profile point: a run-up over the 16 revolutions of the tiny record, starting inside the transient (0.1 s,
  # rounded to the whole revolution 0.12 s at 1000 rpm), which the nominal angle's inversion handles.
  profiles:
    ramp: {kind: ramp, speed_rpm: 1000.0, end_rpm: 1500.0, start_s: 0.06, ramp_s: 0.8}
    fluctuating: null
  profile_torques_Nm: [20.0, 60.0]  # two, so that the cross-speed protocol trains on two healthy profile runs
                                    # with one of the two specimens left out

specimens:
  count: 2

# A coarse finite-element mesh for the paper report's PEM-vs-FE comparison (seconds per depth).
fem:
  size_far_m: 6.0e-4
  size_flank_m: 6.0e-5
  size_crack_m: 4.0e-5
  size_crack_tip_m: 1.0e-5
  path_samples: 8
  mouth_samples: 6

# One severity of each tooth fault for the fault page (reports/faults.html).
faults:
  tip_chip: {depth_mm: [1.8], width_fraction: 0.5}
  spall: {length_mm: [1.0], start_radius_mm: 26.5, width_fraction: 0.5}
  root_crack: {depth_mm: [1.1], angle_deg: 70.0, width_fraction: 1.0}

features:
  record_revolutions: 16           # averages N = 1, 4, 16
  record_channels: [acc_y2, acc_housing, dte]
  revolutions_per_window: 1
  windows_per_run: 3

noise:
  snr_db: [40.0, 20.0]
  floor:
    accelerometer_density_ug_per_rthz: [1.5, 150.0]

# Benchmark (owner E): every model once, the protocols on a few, small grids.
benchmark:
  outer_folds: 3
  inner_folds: 2
  grids:
    classification:
      random_forest: {model__n_estimators: [20], model__min_samples_leaf: [1, 4]}
      spectrum_linear: {pca__n_components: [5], model__C: [1.0]}
    regression:
      random_forest: {model__n_estimators: [20], model__min_samples_leaf: [1, 4]}
      spectrum_linear: {pca__n_components: [5], model__alpha: [1.0]}
  # A list replaces the default's whole: each experiment states every key. The three [all] are one
  # list (&all, *all), which the dataset card's YAML writes once and refers to (&id001, *id001).
  experiments:
    - name: models
      tasks: [detection, severity, regression]
      models: [dummy, linear, knn, svm_rbf, random_forest, hist_gb, spectrum_linear]
      protocols: [group_by_run]
      channel_sets: &all [all]
      noise_levels: clean
    - name: protocols
      tasks: [detection, regression]
      models: [dummy, linear, random_forest]
      protocols: [random_window, leave_one_speed_out, leave_one_load_out]
      channel_sets: *all
      noise_levels: clean
    - name: noise
      tasks: [detection]
      models: [dummy, linear]
      protocols: [group_by_run, train_clean_test_noisy]
      noise_levels: all
      channel_sets: *all
    - name: channels
      tasks: [detection]
      models: [linear]
      protocols: [group_by_run]
      channel_sets: [each]
      noise_levels: clean
  detection:
    one_class: [mahalanobis, isolation_forest, one_class_svm, elliptic_envelope]
    one_class_channel_sets: [all]
    supervised: [linear]
  save_models:
    tasks: [detection]
    models: [linear, spectrum_linear]

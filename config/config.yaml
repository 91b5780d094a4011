# gearlib default configuration: the single source of defaults for the library, the CLI and
# the workflow. Physics values are the source paper's Tables 1 and 2 unless marked
# "assumption" (the paper does not give them) or "calibrated" (derived, see the README).
# SI units throughout; the unit is in each key's name.

gear_pair:
  module_m: 1.5e-3                 # m, Table 1
  teeth_pinion: 36                 # z1, Table 1
  teeth_gear: 90                   # z2, Table 1
  pressure_angle_deg: 20.0         # alpha_0, assumption: standard full-depth teeth
  addendum_coefficient: 1.0        # h_a*, assumption
  dedendum_coefficient: 1.25       # h_f*, assumption
  tooth_width_m: 1.34581e-2        # L, calibrated by gearlib.physics.mesh_stiffness.calibrate_tooth_width (healthy mean mesh stiffness = k_m0)
  youngs_modulus_Pa: 2.06e+11       # E, assumption: steel
  poisson_ratio: 0.3               # nu, assumption: steel
  backlash_m: 1.0e-6               # b_n, Table 1
  mean_mesh_stiffness_N_per_m: 2.747e+8   # k_m0, Table 1 (calibration target)
  mesh_damping_N_s_per_m: 6660.0   # c_m, Table 1

crack:
  angle_deg: 45.0                  # alpha, the paper's crack angle
  g_reading: half_thickness        # point g where h_x falls to h_c1 (SEED_NOTES); or crack_tip

# Six disks: bearing/shaft stations 1, 3 (pinion shaft), 4, 6 (gear shaft); pinion 2; gear 5.
disks:
  mass_kg: [0.41, 0.2, 0.41, 0.41, 1.6, 0.41]                       # m_1..m_6, Table 2
  inertia_kg_m2: [2.63e-4, 9.0e-5, 2.63e-4, 2.63e-4, 3.70e-3, 2.63e-4]  # I_1..I_6, Table 2

pinion_shaft:
  bending_stiffness_N_per_m: 4.71e+8        # k_sp, Table 1
  bending_damping_N_s_per_m: 872.0         # c_sp, Table 1
  torsional_stiffness_N_m_per_rad: 3.45e+4  # k_tp, Table 1
  torsional_damping_N_m_s_per_rad: 75.0    # c_tp, Table 1 (printed as N·s·m)
  bearing_stiffness_N_per_m: 1.04e+9        # k_bp, Table 1
  bearing_damping_N_s_per_m: 144.0         # c_bp, Table 1

gear_shaft:
  bending_stiffness_N_per_m: 4.71e+8        # k_sg, Table 1
  bending_damping_N_s_per_m: 872.0         # c_sg, Table 1
  torsional_stiffness_N_m_per_rad: 3.45e+4  # k_tg, Table 1
  torsional_damping_N_m_s_per_rad: 75.0    # c_tg, Table 1
  bearing_stiffness_N_per_m: 1.04e+9        # k_bg, Table 1
  bearing_damping_N_s_per_m: 408.0         # c_bg, Table 1

operating_point:
  input_torque_Nm: 40.0            # T_p, Table 1; the load torque is T_e = T_p z2 / z1
  speed_rpm: 1000.0                # n_p, Table 1

stiffness:
  positions_per_revolution: 3600   # pinion-angle samples of the mesh stiffness table (a multiple of z1)
  bore_radius_pinion_m: 0.010      # r_int of the pinion body, Sainsot's h_f = r_f / r_int; assumption
  bore_radius_gear_m: 0.020        # r_int of the gear body; assumption
  quadrature_nodes: 16             # Gauss-Legendre nodes on each smooth piece of the tooth
  method: pem                      # crack model of the cracked pair: pem (the paper's) or fem (gearlib.physics.fem; README)

fem:                               # finite-element crack model (gearlib.physics.fem): mesh and solver settings
  teeth_each_side: 1               # healthy teeth each side of the cracked one in the pinion sector
  size_far_m: 2.4e-4               # element size away from the flank and the crack
  size_flank_m: 1.8e-5             # on the loaded flank (a fifth of the Hertzian half-width b ~ 90 um)
  size_crack_m: 1.2e-5             # along the crack faces
  size_crack_tip_m: 3.0e-6         # at the crack tip
  crack_face_friction: 0.0         # Coulomb mu of the crack faces; 0 frictionless, or stuck (README: why)
  path_samples: 30                 # load positions evenly over the path of contact
  mouth_samples: 40                # extra positions within mouth_window_m of the pitch point (crack mouth)
  mouth_window_m: 5.0e-4           # the flap effect peaks within 0.5 mm above the mouth
  contact_iterations: 300          # friction fixed-point limit

simulation:
  fs_hz: 20000.0                   # output sampling rate
  duration_s: 0.36                 # recorded length after the transient (6 revolutions at 1000 rpm)
  transient_s: 0.1                 # discarded start-up
  step_safety: 0.5                 # fraction of the RK4 stability limit used when the step is derived
  periodic_rtol: 1.0e-9            # a run's record repeats its steady-state period where the last revolution
                                   # repeats the one a period before to this fraction of each channel's std
                                   # (gearlib.dynamics.record; measured 1e-14 to 1e-10 on the default grid),
                                   # else it is integrated in full
  mesh_angle: nominal              # where the mesh stiffness and static error are read (gearlib.dynamics.model): nominal,
                                   # the pinion's nominal angle (the paper's model), or actual, nominal plus its torsional
                                   # vibration angle. nominal: actual changes the responses by 0.6-3 % of each channel's
                                   # std (rms) through the mesh phase, not by round-off (README: The mesh at the actual angle)
  speed_profile:                   # the drive's nominal speed n(t) from the start of the transient (gearlib.dynamics.
                                   # speed_profile); n(0) is the run's speed_rpm. The workflow runs constant speeds only
    kind: constant                 # constant (the paper's runs), ramp, sinusoidal or table
    end_rpm: 1500.0                # ramp: speed_rpm until start_s, linearly to end_rpm over ramp_s, then end_rpm. The
    start_s: 0.1                   # defaults are issue 21's check, 600 -> 1500 rpm over 1 s, from where the default
    ramp_s: 1.0                    # transient ends
    amplitude_rpm: null            # sinusoidal: speed_rpm + amplitude_rpm sin(2 pi frequency_hz t). No defaults: no
    frequency_hz: null             # measured speed fluctuation of this drive exists
    file: null                     # table: a CSV with columns time_s [s] and speed_rpm [rpm], from time_s = 0 at speed_rpm
  load_torque:                     # the load T_e(t) = T_e0 (1 + r(t)) on the gear shaft, T_e0 = T_p z2 / z1 (gearlib.dynamics.
                                   # load_torque). The workflow takes it from a profile point only (grid.profiles.<name>.load_torque)
    kind: constant                 # constant (the paper's runs), or random: a seeded Gaussian r (seed, LOAD_STREAM)
    rms_fraction: null             # random: rms of r, a fraction of T_e0, in [0, 0.225] (T_e >= 0.1 T_e0 at 4 rms;
                                   # a realised r below 0.9 of -1 is refused). No defaults: no measured load of this rig
    bandwidth_hz: null             # random: r's power spectral density is flat on (0, bandwidth_hz], zero above; at
                                   # most 0.35 fs_hz, the anti-alias filter's pass band

# The drive (gearlib.dynamics.drive): feed-forward T_p + J_eq dOmega/dt, and a PI speed loop on the motor (disk 1)
# tuned by the symmetric optimum (a = 4) to a crossover f_c: K_p = J_eq 2 pi f_c, K_i = K_p 2 pi f_c / 4, the closed
# loop's double pole at -pi f_c. A load that fluctuates needs the loop (f_c > 0).
drive:
  speed_loop_bandwidth_hz: 0.0     # f_c in [0, 50] Hz. 0: the ideal drive (gains 0, the speed imposed), the paper's
                                   # model and the default dataset's; 10-20 Hz is a usual industrial speed loop's (README:
                                   # The mesh at the actual angle, and speed profiles). A profile point with a random load
                                   # needs f_c > 0, which then drives every run (config/nonstationary.yaml)

# Tooth faults besides the pitch crack (gearlib.physics.faults), each on pinion tooth 0, with their severities
# in the unit of the key. Every severity grid and parameter here is an assumption (no measured fault of this
# pair exists), spread over the fault's allowed range on this pair. Each case is a class of the dataset, run at
# every torque, speed and specimen of the grid like a crack depth (one simulate job per variant and case, each
# as costly as a crack depth's), and a section of reports/faults.html (its stiffness, its independent check,
# spectrum and indicators). Two severities of each graded fault, the fewest a POD fit and a severity regression
# take, to keep the default run short; config/faults-full.yaml has the UoC- and MCC5-like grids. Limits are
# checked before any work.
faults:
  tip_chip:
    depth_mm: [0.6, 1.8]           # h_chip, radial depth of the removed tip from the tip circle; allowed (0, 2.61) mm,
                                   # down to the lowest contact point of the flank. UoC has five chipping
                                   # severities (config/faults-full.yaml)
    width_fraction: 0.5            # w_chip / L: the chip covers half the face width from one end face
  spall:
    length_mm: [0.5, 1.5]          # l, the pit's extent up the profile (arc length of the involute); allowed up to
                                   # the tip, 2.17 mm from start_radius_mm
    start_radius_mm: 26.5          # r_s, radius of the pit's lower edge: in the dedendum just below the pitch circle
                                   # (r = 27 mm), where pitting starts on a driving pinion
    width_fraction: 0.5            # w_spall / L
  root_crack:                      # gearlib.physics.root_crack: from the base circle into the tooth (README: The root crack)
    depth_mm: [0.3, 1.1]           # q; allowed up to the centreline (1.58 mm at 70 deg). Assumption: the pitch crack's
                                   # smallest and largest depths of the default grid, for a crack of the same size at
                                   # the root
    angle_deg: 70.0                # nu, to the tooth centreline. Assumption (no measured path for this pair): 20 deg off
                                   # the normal to the centreline, the README's PEM-against-FE table
    width_fraction: 1.0            # w / L: through the whole width, where the plane FE checks it
  missing_tooth: {}                # tooth 0 broken off at the root: one severity

# ---- Workflow: the experiment grid, variants, specimens, features and the published dataset ----------
# Grid values are written out explicitly: they become file names (crack_0.3mm, ...).
grid:
  crack_depth_mm: [0.0, 0.3, 0.5, 0.7, 0.9, 1.1]   # q at the pinion's pitch circle
  input_torque_Nm: [20.0, 40.0, 60.0]               # T_p; the load torque is always T_e = T_p z2 / z1
  speed_rpm: [600.0, 1000.0, 1500.0]                # n_p, pinion speed
  # Profile points (gearlib.dynamics.profile_points): operating points whose speed follows n(t) from the start of
  # the transient, n(0) = speed_rpm, beside the constant ones; each runs at every torque of profile_torques_Nm,
  # crack depth, fault case and specimen, in every variant (its profile is the tables' profile column). A profile
  # run is integrated in full (no period to repeat): 5.8-6.1 s for the 100 revolutions of features.record_revolutions,
  # 2.3-2.9 CPU s against 0.19 s of a constant run at 1000 rpm; the default's 156 profile runs about triple the
  # simulate stage (README: Profile points). profile_torques_Nm: [] runs none; a point set to null is dropped.
  profiles:
    ramp:                          # a run-up. Assumption: the grid's speed range, 600 -> 1500 rpm, over the record's
      kind: ramp                   # 100 revolutions (100 rev at the mean 1050 rpm take 5.71 s), from the end of the
      speed_rpm: 600.0             # transient (0.1 s = one revolution at 600 rpm), a motor's run-up under speed control
      end_rpm: 1500.0
      start_s: 0.1
      ramp_s: 5.71
    fluctuating:                   # a speed fluctuation about the grid's middle speed. Assumption, no measured basis
      kind: sinusoidal             # for this drive: +-10 % at 5 Hz, the engine's check of tests/test_speed_profile.py
      speed_rpm: 1000.0
      amplitude_rpm: 100.0
      frequency_hz: 5.0
  profile_torques_Nm: [40.0]       # T_p of every profile point: the paper's torque only, to keep the default run short

seed: 20261213                     # root of every random draw (specimens, torques and sensor noise)

# The datasets one run builds: each variant is config/variants/<name>.yaml, holding only the
# sections that differ between variants (errors: the gears' manufacturing errors; sensor: the
# path to the sensor, gearlib.sensors.path).
variants: [idealised, realistic]

# A specimen is one manufactured gear pair: its shaft/bearing scatter and its gear errors are
# drawn once from `seed` and the specimen index (gearlib.dynamics.variation), so the same specimen runs at
# every crack depth, torque and speed (a crack growth history). Each run draws its torque.
specimens:
  count: 3                         # specimens (gear pairs) of each variant
  stiffness_scatter_rel: 0.05      # relative (log-normal) scatter of shaft and bearing stiffness
  damping_scatter_rel: 0.10        # relative (log-normal) scatter of shaft and bearing damping
  torque_scatter_rel: 0.02         # relative scatter of the input torque T_p around the grid value (per run)

features:
  record_revolutions: 100          # each run records this many whole pinion revolutions after the transient:
                                   # 10 s at 600 rpm, 6 s at 1000, 4 s at 1500. Assumption from practice: open
                                   # gearbox datasets record 10 to 60 s (README: Records), and the synchronous
                                   # average takes tens to hundreds of revolutions. The record-level table
                                   # averages N = 1, 4, 16, 64 and all of them (gearlib.signals.records)
  record_channels: [acc_y2, acc_housing, dte]   # the channels of the record-level table, those of them a variant
                                   # records. Assumption: what a rig measures over a long record, the paper's
                                   # response acc_y2, the housing accelerometer and the transmission error of an
                                   # encoder pair; every channel triples the table's cost (README: Records)
  revolutions_per_window: 1        # each published window holds this many whole pinion revolutions
  windows_per_run: 5               # windows published per run: the record's first ones (the dataset does
                                   # not grow with the record)

# Sensor noise (gearlib.signals.noise), added to every recorded channel before the converter. Its
# levels are the tables' noise_level column ("SNR 40 dB", "floor 25 ug/rtHz"), cleanest first.
noise:
  model: snr                       # snr: white noise at an SNR against each channel's own variance (the
                                   # convention of ML benchmark papers); floor: sensor noise in physical
                                   # units, the same whatever the gears do (README: Sensor noise)
  snr_db: [40.0, 30.0, 20.0]       # snr: the levels [dB]
  floor:                           # floor: one sensor per channel kind
    accelerometer_density_ug_per_rthz: [1.5, 25.0, 150.0]   # the levels: each accelerometer's noise density
                                   # [ug/sqrt(Hz)] over the band 0..fs/2. Sensor classes from datasheets: an IEPE
                                   # accelerometer (PCB 352C33: broadband resolution 0.00015 g rms over
                                   # 1 Hz..10 kHz), a low-noise MEMS (ADXL1002: 25) and a general MEMS
                                   # (ADXL313: 150, x and y axes)
    encoder_counts_per_revolution: 18432000   # dte: one angle encoder per shaft; its quantisation. Assumption
                                   # (no measured basis for this rig): an 18 000-line grating interpolated
                                   # 1024 times, the kind of encoder transmission-error rigs use
    mesh_force_N: 2.4              # mesh_force: noise rms [N]. Assumption: 0.05 % of twice the heaviest
                                   # load's mesh force (60 N m / r_b1 = 2.4 kN), a force measurement of
                                   # accuracy class 0.05
    background_m_per_s2: 0.0       # broadband background vibration rms on every accelerometer [m/s^2]; no
                                   # measured basis, so none by default (the sensor alone)

dataset:
  name: gearlib-cracked-spur-gear-vibration
  title: Simulated vibration of a spur gear pair with a pinion tooth crack
  license: CC-BY-4.0
  window_dtype: float32            # storage type of the raw windows (float32 or float64)

# How the simulate stage is cut into jobs (gearlib.data.jobs.job_chunks): the runs of one variant and crack depth
# (or tooth fault case; the baseline records likewise) share its stiffness table; they are split into the fewest
# jobs of at most runs_per_job runs, of even size, so the number of jobs grows with the grid and a cluster of any
# size is used. Basis (README: Jobs of a bounded number of runs): a job's start-up (interpreter, Snakemake's
# preamble, imports, numba's cache) costs about 2.8 CPU s and a run 0.89 CPU s on the default grid, measured, so
# start-up stays under a quarter of a job from 10 runs on; with 64, every job of a cut set holds at least 32 runs
# (start-up at most 9 %). The data do not depend on it (tests/test_jobs.py, tests/test_slurm.py).
jobs:
  runs_per_job: 64

# ---- ML benchmark (gearlib.ml.config, gearlib.ml.protocols) -----------------------------------------------
# Every experiment evaluates all combinations of its lists; combinations repeated across
# experiments run once. Protocols: group_by_run, random_window (leaky, shown for contrast),
# leave_one_speed_out, leave_one_load_out, train_clean_test_noisy. channel_sets: all | each | a
# channel name. noise_levels: clean (the cleanest noise level) | all (train and test at each level).
benchmark:
  seed: 0                          # random_state of every splitter and model
  outer_folds: 5                   # group k-fold folds of group_by_run / random_window
  inner_folds: 3                   # group k-fold folds of the hyperparameter search (by run)
  spectrum_orders: 80              # shaft orders 1..80 of each channel's window (mesh order z1 = 36)
  classifier_variant: realistic    # the classifier experiments and saved models run on this variant only:
                                   # they are most of the benchmark's cost (detection runs on every variant)
  grids:                           # pipeline parameter names: model__<param>, pca__<param>
    classification:
      linear: {model__C: [0.1, 1.0]}
      knn: {model__n_neighbors: [5, 15]}
      svm_rbf: {model__C: [1.0, 10.0]}
      random_forest: {model__n_estimators: [60], model__min_samples_leaf: [1, 4]}
      hist_gb: {model__learning_rate: [0.1], model__max_iter: [50], model__max_leaf_nodes: [15], model__max_bins: [63]}
      spectrum_linear: {pca__n_components: [10], model__C: [1.0]}   # the inner search chose 10 of [10, 30]
                                   # in 30 of 32 outer folds (detection, severity; default run): 1 fit, not 7
    regression:
      linear: {model__alpha: [0.1, 1.0, 10.0]}
      knn: {model__n_neighbors: [5, 15]}
      svm_rbf: {model__C: [1.0, 10.0], model__epsilon: [0.02]}
      random_forest: {model__n_estimators: [60], model__min_samples_leaf: [1, 4]}
      hist_gb: {model__learning_rate: [0.1], model__max_iter: [50], model__max_leaf_nodes: [15], model__max_bins: [63]}
      spectrum_linear: {pca__n_components: [30], model__alpha: [1.0]}   # the inner search chose 30 of [10, 30]
                                   # in 13 of 16 outer folds (regression; default run): 1 fit, not 7
  experiments:
    # The default experiments are the lean set; config/benchmark-full.yaml adds hist_gb and runs
    # random_forest in every experiment (about 4 times this benchmark's fitting time; README).
    - name: models                 # every model but hist_gb, split by run
      tasks: [detection, severity, regression]
      models: [dummy, linear, knn, svm_rbf, random_forest, spectrum_linear]
      protocols: [group_by_run]
      channel_sets: [all]
      noise_levels: clean
    - name: protocols              # the leaky split and the held-out operating conditions
      tasks: [detection, severity, regression]
      models: [dummy, linear, spectrum_linear]
      protocols: [random_window, leave_one_speed_out, leave_one_load_out]
      channel_sets: [all]
      noise_levels: clean
    - name: noise                  # scores per noise level, and trained clean / tested noisy
      tasks: [severity, regression]  # detection per noise level: the detection section (benchmark.detection)
      models: [dummy, linear]
      protocols: [group_by_run, train_clean_test_noisy]
      channel_sets: [all]
      noise_levels: all
    - name: channels               # which sensor location carries the fault (detection: the
      tasks: [severity]            # per-channel indicator thresholds of benchmark.detection)
      models: [linear]
      protocols: [group_by_run]
      channel_sets: [each]
      noise_levels: clean
  detection:                       # alarms at a fixed false-alarm rate and their POD (gearlib.ml.detection)
    false_alarm_rates: [0.01, 0.05]  # thresholds from out-of-fold scores of healthy training runs only
    indicators: [fm4, na4, nb4, m6a, m8a, er, kurtosis, ser]   # a threshold per indicator and channel
    one_class: [mahalanobis, isolation_forest, one_class_svm, elliptic_envelope]   # on the indicators
    one_class_channel_sets: [all, dte]
    supervised: [linear, spectrum_linear]   # classifiers (class weights balanced) at the same rates; random_forest
                                     # doubles the detection stage (0.60 balanced accuracy at 1 %, 40 dB);
                                     # minirocket (raw windows) adds ~35 CPU s a noise level and is at chance
                                     # here (ROC AUC 0.46 at 40 dB, gearlib.ml.detection): opt in by listing it
    minirocket_kernels: 10000        # MiniRocket features of the minirocket detector
    baselines: [global, condition]   # condition: relative to the healthy baseline of the same torque and speed
    pod_link: logit                  # MIL-HDBK-1823A hit/miss model: logit in ln(depth)
    pod_scale: log
    reference: [fm4, dte]            # the textbook detector reported beside the best
    folds: [leave_one_specimen_out]  # outer folds: one whole gear pair held out, a new gearbox. group_by_run
                                     # (config/benchmark-full.yaml) tests runs of specimens whose healthy runs
                                     # trained the detector, and doubles the detection stage's cost
    feature_sets: [standard, specimen_baseline]     # specimen_baseline: with the features relative to the
                                     # specimen's own baseline record (variants with baseline.enabled)
    baseline_indicators: [na4_star, nb4_star, residual_bl_kurtosis, difference_bl_kurtosis,   # in place of
                          residual_bl_energy, difference_bl_energy, delta_fm4, delta_ser]   # indicators there
    baselines_with_specimen: [global]  # the specimen baseline is already this gearbox at this torque and speed
  averaging:                       # detection per revolutions averaged N (gearlib.ml.averaging, the records table):
                                   # benchmark.detection with these keys replaced
    one_class: [mahalanobis]       # the other one-class models and the classifier were this section's best detector
    supervised: []                 # in 11 of 60 cells, by at most 0.033 balanced accuracy (1 %), for 870 detector
                                   # jobs against these 270 (the section took 288 s with them, default run);
                                   # config/benchmark-full.yaml runs them. No order spectra in the record table
                                   # (spectrum_linear); minirocket sees the residual of each average: opt in by
                                   # listing it under supervised
  faults:                          # the fault-type benchmark (gearlib.ml.fault_types), run where the dataset has
                                   # tooth faults besides the pitch crack: on every row, the crack benchmark above
                                   # on the healthy and pitch-crack rows only
    models: [dummy, linear, random_forest]   # fault-type classifiers and, as regressors, the severity models.
                                   # Assumption (no fault data measured yet): the crack benchmark's lean set, dummy
                                   # for chance and random_forest for boundaries between fault types a linear model
                                   # cannot draw; the indicator table only (no order spectra of the tooth faults)
    protocols: [leave_one_specimen_out, leave_one_speed_out, leave_one_load_out]   # a new gearbox and unseen
                                   # operating conditions (issue 20's protocols), trained and tested at the cleanest
                                   # noise level; train_clean_test_noisy opts in to the levels' test
    severity_protocols: [leave_one_specimen_out]   # the severity per fault type on a new gearbox
    detection_noise_levels: clean  # detection per fault type at the cleanest level only, for cost: each level costs
                                   # as much again (every detector x fault); all: at each level
    grids:                         # in place of benchmark.grids: one setting per model, no inner search. Assumption,
      classification:              # for cost: scikit-learn's default penalty and benchmark.grids' 60 trees; with the
        linear: {model__C: [1.0]}  # search of benchmark.grids the classifiers and regressors took 22 s, not 4 s (README)
        random_forest: {model__n_estimators: [60], model__min_samples_leaf: [1]}
      regression:
        linear: {model__alpha: [1.0]}
        random_forest: {model__n_estimators: [60], model__min_samples_leaf: [1]}
    detection:                     # benchmark.detection with these keys replaced; detectors run once on every row
      one_class: [mahalanobis]     # Assumption, for cost: the crack benchmark's one-class models other than
      one_class_channel_sets: [all]  # mahalanobis and the dte channel set are left to opt in
      supervised: [linear]         # trained on every fault against healthy (no spectra or raw windows here)
  speed_shift:                     # the cross-speed protocol (gearlib.ml.speed_shift), run where the dataset has
                                   # speed-profile rows (profile other than constant): train at constant speed, test
                                   # under a varying speed and the reverse, a specimen held out in each fold
    directions: [constant_to_profile, profile_to_constant]
    feature_groups:                # the detectors' indicators and the classifiers' inputs of each feature set
      order_tracked: [fm4, na4, nb4, m6a, m8a, er, ser]    # of the TSA (resampled from the tacho pulses)
      time_domain: [kurtosis, rms, peak_factor, impulse_factor, skewness]   # of the raw window
    tasks: [severity, fault_type]  # the crack-depth classes; the fault type where the dataset has tooth faults
    models: [dummy, linear, random_forest]   # Assumption (no profile data yet): the fault-type benchmark's set
    grids:                         # in place of benchmark.grids: one setting per model, no inner search (cost)
      classification:
        linear: {model__C: [1.0]}
        random_forest: {model__n_estimators: [60], model__min_samples_leaf: [1]}
    detection:                     # benchmark.detection with these keys replaced (indicators: the feature group's)
      one_class: [mahalanobis]     # Assumption, for cost: as benchmark.faults.detection
      one_class_channel_sets: [all]
      supervised: [linear]
      folds: [leave_one_specimen_out]   # the only folds allowed: the test specimen's runs, new in either domain
      feature_sets: [standard]     # the only set allowed: the specimen-baseline features are not compared here
  save_models:                     # fitted on every run (clean level, all channels), saved with skops
    tasks: [detection, severity, regression]
    models: [linear, random_forest, spectrum_linear]

# ---- Reports (gearlib.report.paper_page, dataset_page, benchmark_page; gearlib.report.figures) ------------
# The paper's three cases, run nominally (no specimen variation, no sensor noise) at its
# operating point, for reports/paper.html. Depths are written as in grid.crack_depth_mm so the
# stiffness tables (data/stiffness/<crack model>/crack_{q}mm.parquet) are shared.
paper:
  crack_depth_mm: [0.0, 0.7, 1.1]  # q: healthy and the paper's two cracks
  input_torque_Nm: 40.0            # T_p, Table 1 (T_e = 100 N·m follows)
  speed_rpm: 1000.0                # n_p, Table 1
  duration_s: 0.36                 # recorded length after the transient: 6 pinion revolutions
  channel: acc_y2                  # channel of the time-response and spectrum figures

report:
  dataset_channel: acc_y2          # channel of the dataset report's distribution and trend figures
  dataset_features: [kurtosis, peak_factor, impulse_factor, rms, fm4, na4, ser]

# A grid a hundred times the default (16200 pitch-crack runs at constant speed per variant against 162), laid over
# config/config.yaml. Meant for a cluster: snakemake --profile profiles/slurm --configfile config/huge.yaml
# Twelve crack depths (0.1 mm steps), nine input torques (5 N m steps), ten speeds (100 rpm steps) and fifteen
# specimens, per variant: 12 x 9 x 10 x 15 = 16200 = 100 x (6 x 3 x 3 x 3). The fault cases run at every torque,
# speed and specimen, the profile points at every depth, fault case and specimen, as in the default.
# Its jobs, their resources and its cost on 1, 10 and 100 nodes: README, "Large grids".
grid:
  crack_depth_mm: [0.0, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 1.0, 1.1]
  input_torque_Nm: [20.0, 25.0, 30.0, 35.0, 40.0, 45.0, 50.0, 55.0, 60.0]
  speed_rpm: [600.0, 700.0, 800.0, 900.0, 1000.0, 1100.0, 1200.0, 1300.0, 1400.0, 1500.0]

specimens:
  count: 15

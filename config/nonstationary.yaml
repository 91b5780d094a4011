# Non-stationary operation (issue 21): the profile points under a speed-controlled drive, the fluctuating point
# also under a fluctuating load, at every torque of the grid. Laid over config/config.yaml:
#   snakemake --cores 2 --configfile config/nonstationary.yaml
# Every value here is an assumption: no measured drive, speed or load record of this rig exists.
simulation:
  mesh_angle: actual               # the load turns the pinion off its nominal angle (README: The mesh at the actual
                                   # angle): read the mesh where the pinion is
drive:
  speed_loop_bandwidth_hz: 20.0    # a usual industrial speed loop's crossover; it holds every run of the grid
grid:
  profiles:
    fluctuating:
      load_torque:                 # T_e(t) = T_e0 (1 + r(t)): r Gaussian, rms 2 % of T_e0, flat to 20 Hz. The paper's
        kind: random               # train has no motor rotor (J_eq = 1.29e-3 kg m²), so even this moves the speed off
        rms_fraction: 0.02         # n(t) by about 40 rpm rms under the 20 Hz loop (measured 38-40 rpm, three seeds, 6 s)
        bandwidth_hz: 20.0
  profile_torques_Nm: [20.0, 40.0, 60.0]

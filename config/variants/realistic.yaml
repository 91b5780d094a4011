# Real gears: manufacturing errors of both gears at an ISO 1328-1:2013 flank tolerance class
# (gearlib.physics.gear_errors). Sections laid over config/config.yaml.
purpose: >-
  what detection can do on a real gearbox: gears with the manufacturing errors of their accuracy
  grade, which hide a small crack in any single record; a crack is found against the
  specimen's own healthy baseline, as condition monitoring does
errors:
  model: iso1328                   # pitch, profile slope and form of every tooth of both gears, runout of both
  grade: 5                         # ISO 1328-1 flank tolerance class. Assumption: these gears (m_n = 1.5 mm,
                                   # d1 = 54 mm, d2 = 135 mm) ground, and tooth grinding is usually quoted at
                                   # classes 4 to 6; 5 is the middle. Class 5 gives f_pT = 5.5 / 5.5 um,
                                   # F_pT = 17 / 20 um, f_HaT = 4.7 / 4.7 um, f_faT = 6.0 / 6.0 um,
                                   # F_aT = 7.5 / 7.5 um and F_rT = 15 / 18 um (pinion / gear)
  tolerance_sigmas: 3.0            # each tolerance at 3 standard deviations: 99.73 % of the drawn deviations within
# The path to the sensor (gearlib.sensors.path): a tacho, a housing accelerometer, a 16-bit converter.
sensor:
  tachometer: true                 # tacho channel, one pulse per pinion revolution; windows and TSA follow it
  housing:                         # acc_housing: an accelerometer on the pinion shaft's bearing housing
    bearings: [1, 3]               # feels the pinion-shaft bearings' forces
    resonances:                    # assumption: a cast housing of some tens of kg with its first modes at a few
                                   # kHz and the 3-4 % damping of bolted cast structures; neither on a mesh
                                   # harmonic of the grid's speeds (k x 360, 600, 900 Hz), which would favour one
      - {natural_frequency_hz: 2650.0, damping_ratio: 0.03, modal_mass_kg: 10.0}
      - {natural_frequency_hz: 5150.0, damping_ratio: 0.04, modal_mass_kg: 15.0}
  adc:                             # quantisation after the sensor noise, of the measurable channels (the
    bits: 16                       # accelerations; dte and mesh_force stay unquantised)
    range:                         # full scale [m/s^2]: about 3 times the peak at the heaviest load (60 N·m,
      acc_y1: 9806.65              # class 5 errors, 3 specimens: 2803 m/s^2 on acc_y2, 974 on acc_housing),
      acc_y3: 9806.65              # as +-1000 g ...
      acc_y4: 9806.65
      acc_y6: 9806.65
      acc_y2: 9806.65
      acc_y5: 9806.65
      acc_housing: 4903.325        # ... and +-500 g
    overrange: clip                # a missing tooth's strike goes beyond these ranges (16 150 m/s^2 on acc_y2 at
                                   # 20 N·m), and a range wide enough for it would bury the healthy signal in the
                                   # 16-bit steps: the converter clips, as a real one does, and the tables count
                                   # it (adc_clipped_samples). No other run reaches the rails
baseline:
  enabled: true                    # a healthy baseline record per specimen and operating point, and the
                                   # features of each run relative to it (gearlib.signals.features, README)
# Sensor noise in physical units (gearlib.signals.noise): the accelerometers', the encoders' and the
# force measurement's own floors, which do not grow with the gears' errors as an SNR would.
noise:
  model: floor

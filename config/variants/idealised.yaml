# The idealised gears (the dataset before issue 12): near-perfect teeth, so the crack is the
# largest once-per-revolution pattern in the signals. Sections laid over config/config.yaml.
purpose: >-
  the model's crack signature in isolation: near-perfect teeth, so the crack is the largest
  once-per-revolution pattern; comparable with earlier results and with the source paper
errors:
  model: ideal                     # pinion tooth profile offsets only, one per tooth (gearlib.physics.gear_errors)
  tooth_error_std_m: 1.0e-8        # std of each pinion tooth's offset [m]: 10 nm, a hundred times below
                                   # real errors (gearlib.dynamics.variation says why this value)
# The path to the sensor (gearlib.sensors.path): none; the signals are the model's own, at the nominal speed.
sensor:
  tachometer: false
  housing: null
  adc: null
baseline:
  enabled: true                    # a healthy baseline record per specimen and operating point, and the
                                   # features of each run relative to it (gearlib.signals.features, README)

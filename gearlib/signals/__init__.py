"""From the recorded response to the features: tacho pulse times, the ADC, spectra, TSA, condition indicators and dimensionless indices."""

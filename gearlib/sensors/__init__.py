"""The parts of the sensor path that run inside the integrator: its configuration, the tachometer probe and the housing transfer path."""

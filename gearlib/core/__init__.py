"""The foundation every stage may import: parameters, Parquet I/O, channels, seeds, progress.

Nothing here imports a stage (physics, sensors, dynamics, signals, data, ml, publish, report).
"""

"""The published dataset: its columns (schema), one run's tables (runs), the simulate job's driver (jobs),
the assembled tables (assembly), their descriptors (descriptors) and the dataset card (card)."""

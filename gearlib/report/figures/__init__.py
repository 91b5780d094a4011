"""Figures of the reports, one module per page (`paper`, `dataset`, `benchmark`) and what they share
(`common`: the figure grid, PNG bytes, depth colours)."""

"""Publishing: the one step that joins data and ml, the dataset card with what the benchmark of its tables found."""

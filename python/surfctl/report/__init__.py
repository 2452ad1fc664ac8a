"""Reports of runs: the figures and the fault-case (robustness) tables."""

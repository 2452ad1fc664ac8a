"""Running a scenario: the log and its fields, the progress bar, ``Simulation``, the summary against the claims."""

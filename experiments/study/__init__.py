"""What a study renders and scores: the study file, its plan, the runner, the results table,
the error budget, and the tuning of the seed's knobs."""

"""The error studies, in four rooms that import only downwards: ``measure`` (what an error is),
``runs`` (how renders are made and kept), ``study`` (what a study renders and scores) and
``report`` (the figures and tables made from a study's results)."""

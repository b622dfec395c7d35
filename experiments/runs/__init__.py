"""How renders are made and kept: the content-addressed cache and its locks, reproduction files,
the executors that run renders, time estimates, progress, and records of failed renders."""

"""Metrics, effect definitions, studies, runner, results, figures and the command line."""

"""What an error is: the metrics, each effect's buffers and masks, render directories, the
composite's numpy twin and oracle attribution, the flags on a score, regression thresholds."""

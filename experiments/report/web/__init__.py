"""The supplemental web report of a study: a static folder that opens from ``file://``.

``build_report(out_dir)`` (``experiments.report.web.build``) writes ``OUT/report/``: an index
with the paper table and the error budget, one comparison page per scene x effect (and per sweep
point) where the real-time images of every variant flip against the reference, with a wipe,
synchronised zoom and pan, an exposure control over half-float HDR data and the error maps of
each pair, the sweep figures with a link on every point, and the render settings of every
image. The browser components it uses are installed by ``make setup`` (``npm ci``) and copied
into ``OUT/report/vendor/`` (``experiments.report.web.vendor``).

Example::

    >>> from experiments.report.web.build import build_report
    >>> summary = build_report("results/smoke")
"""

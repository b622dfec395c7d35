"""The error budget's oracle rows: one real-time render's composite with reference terms in it.

Two kinds of oracle rows, each on one base render that the budget already makes:

- ``oracle``, on the ``seed`` render: ``oracle:none``, ``oracle:<term>``, ``oracle:all``;
- ``best_oracle``, on the ``best`` render (every effect at its ``best`` variant):
  ``best+oracle:none``, ``best+oracle:<term>``, ``best+oracle:all``.

And one row on no real-time render at all, kind ``composed``: ``reference:composed``, the
reference's own four terms, water mask and solids composed by best's composite twin. It is
what a pipeline that composes exact terms as best does, once at each pixel's centre, would
score. Where it stays above the noise floor, the rest lies in the composition itself: the
terms are taken along the ray through each pixel's centre, where the reference's final image
averages its rays over the pixel (a texture finer than a pixel, the floor's tile joints seen
at a distance, is sampled there, not filtered). A pipeline that filters what a pixel sees
(best's solids filter their tiles) can score below it.

``<base>oracle:none`` is the base's composite recomputed by the composite twin with the base's
own composite and absorption variants (``experiments.measure.composite_twin``): the base's
final image wherever the twin is exact, and the baseline the kind's falls are measured from.
``<base>oracle:<term>`` replaces one water-surface term (``TERMS``: fresnel, reflection,
refraction, absorption) by the reference's, ``<base>oracle:all`` all four
(``experiments.measure.oracle``). Scored against reference seed k, the terms come from seed
k + 1 (cyclically), so that their noise is independent of the image they are scored against.

The two kinds are kept apart because their falls have different baselines: the seed's term that
costs the most need not be best's, and a reader (or a count over scenes) that picks the rows of
one kind never mixes the two.

Example::

    >>> scores = oracle_scores(realtime, references, ("fresnel",), (0.02, 0.08, 0.1),
    ...                        ior=1.333, variants={"composite": "physical"})
    >>> scores["flip"].score
"""

from __future__ import annotations

import numpy as np

from experiments.measure.composite_twin import twin_of
from experiments.measure.effects import EFFECTS, compare
from experiments.measure.oracle import TERMS, oracle_composite
from experiments.measure.seed_scores import SeedScore
from experiments.measure.seed_statistics import mean_interval

METRICS_SHOWN = ("ssim", "flip", "ciede2000")  # the composite metrics of every budget row
ORACLE, BEST_ORACLE = "oracle", "best_oracle"  # the kinds of oracle rows
NONE, ALL = "none", "all"
TWINNED = ("composite", "absorption")  # the effects whose variant the twin recomputes
PREFIXES = {ORACLE: "", BEST_ORACLE: "best+"}  # kind -> what its configurations start with
BASES = {ORACLE: "seed", BEST_ORACLE: "best"}  # kind -> the upgrade configuration it starts from
COMPOSED, REFERENCE_COMPOSED = "composed", "reference:composed"  # the kind, its one row


def oracle_configuration(kind: str, term: str) -> str:
    """The configuration of ``kind`` that takes ``term`` (or ``none``, ``all``) from the
    reference: ``oracle:fresnel``, ``best+oracle:all``."""
    return f"{PREFIXES[kind]}oracle:{term}"


def oracle_terms(kind: str) -> dict[str, tuple[str, ...]]:
    """Configuration -> the terms taken from the reference, for the oracle rows of ``kind``."""
    return {oracle_configuration(kind, NONE): (),
            **{oracle_configuration(kind, term): (term,) for term in TERMS},
            oracle_configuration(kind, ALL): TERMS}


def baseline(kind: str) -> str:
    """The configuration the falls of ``kind`` are measured from: its ``oracle:none``."""
    return oracle_configuration(kind, NONE)


def term_of(configuration: str) -> str:
    """The term (or ``none``, ``all``) of an oracle configuration of either kind."""
    return configuration.split("oracle:", 1)[1]


ORACLE_TERMS = oracle_terms(ORACLE)
BEST_ORACLE_TERMS = oracle_terms(BEST_ORACLE)
ORACLES, BEST_ORACLES = tuple(ORACLE_TERMS), tuple(BEST_ORACLE_TERMS)
AGGREGATES = tuple(oracle_configuration(kind, term) for kind in PREFIXES
                   for term in (NONE, ALL))  # the configurations that replace no single term


def twin_problem(variants: dict[str, str]) -> str | None:
    """Why the composite twin cannot recompute a render of ``variants`` (None when it can)."""
    for effect in TWINNED:
        try:
            twin_of(effect, variants.get(effect, "seed"))
        except KeyError as error:  # NoTwinError: an unknown variant or one without a twin
            return str(error.args[0])
    return None


def twin_variants(variants: dict[str, str]) -> tuple[str, str]:
    """The composite and absorption variants the twin recomputes a render of ``variants``
    with, in ``oracle_composite``'s order."""
    return tuple(variants.get(effect, "seed") for effect in TWINNED)


def _scores_over_seeds(images: list[np.ndarray], references: list[dict]
                       ) -> dict[str, SeedScore]:
    """Composite scores of ``images[k]`` against reference seed k: the mean and interval."""
    per_seed = [compare(EFFECTS["composite"], {"final": image.astype(np.float32)}, reference,
                        METRICS_SHOWN) for image, reference in zip(images, references)]
    return {metric: SeedScore(values, *mean_interval(values))
            for metric in METRICS_SHOWN
            for values in [tuple(float(s[metric]) for s in per_seed)]}


def oracle_scores(realtime: dict, references: list[dict], names, water_colour, *, ior: float,
                  variants: dict[str, str]) -> dict[str, SeedScore]:
    """Composite scores of one render with ``names`` terms from the reference, recomputed with
    the render's own composite and absorption ``variants``: against seed k, with the terms of
    seed k + 1 (cyclically), the mean and interval over k."""
    twins = twin_variants(variants)
    images = [oracle_composite(realtime, references[(k + 1) % len(references)], names,
                               water_colour, *twins, ior=ior) for k in range(len(references))]
    return _scores_over_seeds(images, references)


def composed_scores(references: list[dict], water_colour, *, ior: float,
                    variants: dict[str, str]) -> dict[str, SeedScore]:
    """Scores of the reference's own terms, mask and solids composed with ``variants``'
    composite and absorption twins: seed k + 1's composed image (cyclically) against seed
    k's final image, the mean and interval over k. Where the composition reproduced the
    reference's final image, these would be its noise floor."""
    twins = twin_variants(variants)
    others = [references[(k + 1) % len(references)] for k in range(len(references))]
    images = [oracle_composite(other, other, TERMS, water_colour, *twins, ior=ior)
              for other in others]
    return _scores_over_seeds(images, references)


def kind_scores(kind: str, realtime: dict, references: list[dict], water_colour, *, ior: float,
                variants: dict[str, str]) -> dict[str, dict[str, SeedScore]]:
    """Configuration -> metric -> score, every oracle row of ``kind`` on the render whose
    buffers are ``realtime`` and whose variants are ``variants``."""
    return {configuration: oracle_scores(realtime, references, names, water_colour, ior=ior,
                                         variants=variants)
            for configuration, names in oracle_terms(kind).items()}


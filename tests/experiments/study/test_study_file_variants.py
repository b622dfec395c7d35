"""Which variants studies measure: ``variants = "all"`` (or one effect's ``"all"``) is exactly
the shipped variants, and every shipped variant is measured by some shipped study."""

import pytest

from experiments.study.study_file import StudyError, load_study, shipped_studies, study_from_dict
from realtime.variants import EFFECTS, effect_variants

SHIPPED = {effect: tuple(names) for effect, names in effect_variants().items()}


def test_every_shipped_variant_is_measured_by_a_shipped_study():
    measured = set()
    for name in shipped_studies():
        study = load_study(name)
        measured |= {(effect, v) for effect in study.effects for v in study.variants[effect]}
    missing = [f"{effect}={name}" for effect, names in SHIPPED.items() for name in names
               if (effect, name) not in measured]
    assert not missing, (f"no shipped study measures {', '.join(missing)}: list it in a study's "
                         "[variants] (experiments/study/studies/default.toml)")


def test_variants_all_is_every_shipped_variant_of_every_effect():
    study = study_from_dict({"scenes": ["pool"], "variants": "all"}, "all.toml")
    assert study.variants == SHIPPED
    assert tuple(study.variants) == EFFECTS


def test_the_paper_study_measures_exactly_the_shipped_variants():
    assert load_study("paper").variants == SHIPPED


def test_all_for_one_effect_and_only_the_studys_effects():
    study = study_from_dict({"scenes": ["pool"], "effects": ["caustics", "fresnel"],
                             "variants": {"caustics": "all", "fresnel": ["seed", "schlick"]}},
                            "one.toml")
    assert study.variants == {"caustics": SHIPPED["caustics"], "fresnel": ("seed", "schlick")}
    study = study_from_dict({"scenes": ["pool"], "effects": ["shadows"], "variants": "all"},
                            "one.toml")
    assert study.variants == {"shadows": SHIPPED["shadows"]}


def test_all_takes_the_known_variants_when_given():
    known = {"caustics": ["seed", "area_ratio", "bright"]}
    study = study_from_dict({"scenes": ["pool"], "effects": ["caustics"], "variants": "all"},
                            "known.toml", known_variants=known)
    assert study.variants == {"caustics": ("seed", "area_ratio", "bright")}


@pytest.mark.parametrize(("variants", "key"), [
    ("most", "variants"),
    (["seed"], "variants"),
    ({"caustics": "most"}, "variants.caustics"),
    ({"glare": "all"}, "variants.glare"),
])
def test_a_bad_variants_value_names_its_key(variants, key):
    with pytest.raises(StudyError) as caught:
        study_from_dict({"scenes": ["pool"], "variants": variants}, "bad.toml")
    assert caught.value.key == key
    assert "all" in caught.value.message or key == "variants.glare"

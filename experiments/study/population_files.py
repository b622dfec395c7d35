"""A study's population in its output folder: every drawn scene as a scene file, and the design.

Layout::

    OUT/population/<label>.toml   each drawn scene (``p007.toml``), loadable as any scene file
                                  (``waterbench scene check``, ``view``, ``render --scene``)
    OUT/population/design.csv     label, index, redraws, then one column per drawn key, named
                                  by the dotted key, in the order of ``[population.ranges]``

Each file is written atomically. Scene files of labels the population no longer has (a
smaller ``count``) are removed, and so are the design and the scene files when the study has
no population, so the folder always describes the study that ran last.

Example::

    write_population_files("results/pop", study)   # [.../p000.toml, ..., .../design.csv]
"""

from __future__ import annotations

from pathlib import Path

import pandas as pd

from scene.files import atomic_write, write_text
from scene.loading import dump_toml

POPULATION_DIR = "population"
DESIGN_FILE = "design.csv"
DESIGN_COLUMNS = ("label", "index", "redraws")  # then the drawn keys
# The tables written from a population study's results (experiments.study.population_tables),
# each as OUT/<name>.parquet and .csv.
TABLES = ("population", "population_summary", "largest_source", "sensitivity")


def population_dir(out_dir) -> Path:
    return Path(out_dir) / POPULATION_DIR


def design_table(population) -> pd.DataFrame:
    """One row per drawn scene: label, index, redraws and its drawn value of every key."""
    rows = [{"label": label, "index": draw.index, "redraws": draw.redraws, **draw.values}
            for label, draw in population.draws.items()]
    return pd.DataFrame(rows, columns=[*DESIGN_COLUMNS, *population.keys])


def write_population_files(out_dir, study) -> list[Path]:
    """Write the study's drawn scenes and design under ``OUT/population`` (nothing when the
    study has none, and what an earlier population left is removed)."""
    folder = population_dir(out_dir)
    population = study.population
    labels = set(population.draws) if population is not None else set()
    if folder.is_dir():
        for stale in [p for p in folder.glob("*.toml") if p.stem not in labels]:
            stale.unlink()
    if population is None:
        (folder / DESIGN_FILE).unlink(missing_ok=True)
        if folder.is_dir() and not any(folder.iterdir()):
            folder.rmdir()
        return []
    written = []
    for label in population.draws:
        path = folder / f"{label}.toml"
        write_text(path, dump_toml(study.scenes[label]))
        written.append(path)
    table = design_table(population)
    design = folder / DESIGN_FILE
    atomic_write(design, lambda tmp: table.to_csv(tmp, index=False))
    return [*written, design]

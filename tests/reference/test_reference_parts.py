"""Receiver parts and their texel grids (pure numpy, no Mitsuba)."""

from __future__ import annotations

import numpy as np
import pytest

from reference.errors import ReferenceUserError
from reference.parts import TexelGrid, albedo_texture, receiver_parts, split_mesh
from reference.quality import preset
from scene.geometry import object_mesh
from scene.loading import load_scene, with_overrides
from scene.model import SceneObject
from scene.patterns import albedo_at
from tests.reference.reference_scenes import small_pool


def test_merged_meshes_split_into_one_to_one_uv_parts():
    box = object_mesh(SceneObject(kind="box", center=(0, 0, 0), size=(1, 2, 3)), 0)
    cylinder = object_mesh(SceneObject(kind="cylinder", center=(0, 0, 0), radius=0.2), 1, 16)
    sphere = object_mesh(SceneObject(kind="sphere", center=(0, 0, 0), radius=0.5), 2, 16)
    assert len(split_mesh(box)) == 6
    assert len(split_mesh(cylinder)) == 3
    assert len(split_mesh(sphere)) == 1
    parts = split_mesh(box)
    assert sum(len(p.faces) for p in parts) == len(box.faces)
    for p in parts:
        assert p.faces.max() < len(p.positions)
        assert np.allclose(p.normals, p.normals[0])  # one face of the box each
        uv = p.normalised_uvs()
        assert uv.min() >= 0.0 and uv.max() <= 1.0


def test_pool_parts_cover_every_solid():
    scene = load_scene("pool")
    names = [p.name for p in receiver_parts(scene)]
    assert names[:5] == ["floor", "wall_west", "wall_east", "wall_north", "wall_south"]
    # 14 faces of the pool's closed block, the sphere, the cylinder's side and two caps
    assert len(names) == len(set(names)) == 14 + 1 + 3


def test_albedo_texture_is_the_pattern_at_texel_centres():
    scene = small_pool()
    floor = receiver_parts(scene)[0]
    grid = TexelGrid.for_part(floor, 50.0)
    assert (grid.width, grid.height) == (100, 100)
    texture = albedo_texture(scene, floor, grid)
    u, v = grid.centres()
    np.testing.assert_array_equal(texture, albedo_at(scene.material("tiles"), u, v))
    assert len(np.unique(texture[..., 0])) == 2  # tiles and grout
    assert grid.texel_area == pytest.approx(0.02**2)


def test_bilinear_lookup_reproduces_a_linear_ramp():
    scene = small_pool()
    grid = TexelGrid.for_part(receiver_parts(scene)[0], 10.0)
    u, v = grid.centres()
    ramp = np.stack([u, v, u + v], -1)
    rng = np.random.default_rng(0)
    uv = rng.uniform(0.05, 0.95, (500, 2))
    got = grid.sample_bilinear(ramp, uv)
    np.testing.assert_allclose(got[:, 0], uv[:, 0] * 2.0, atol=1e-9)
    np.testing.assert_allclose(got[:, 1], uv[:, 1] * 2.0, atol=1e-9)


def test_quality_presets_grow_and_unknown_is_a_user_error():
    p, s, q = preset("preview"), preset("standard"), preset("paper")
    assert p.spp < s.spp < q.spp and p.photons < s.photons < q.photons
    with pytest.raises(ReferenceUserError, match="preview, standard, paper"):
        preset("ultra")


def test_outside_of_the_block_is_coarser_unless_the_camera_faces_it():
    scene = load_scene("pool")
    parts = {p.name: p for p in receiver_parts(scene)}
    side, deck = parts["side_south"], parts["deck_south"]
    assert side.texel_scale == 0.25 and deck.texel_scale == 1.0
    coarse, fine = TexelGrid.for_part(side, 64.0), TexelGrid.for_part(deck, 64.0)
    assert coarse.width / side.uv_size[0] == 16.0 and fine.width / deck.uv_size[0] == 64.0
    # from 15 m the camera looks at the block's south side: it gets the full density back
    far = with_overrides(scene, {"camera.position.2": 15.0})
    assert {p.name: p for p in receiver_parts(far)}["side_south"].texel_scale == 1.0
    assert {p.name: p for p in receiver_parts(far)}["side_north"].texel_scale == 0.25


def test_a_part_narrower_than_a_texel_gets_a_grid_mitsuba_takes():
    """A thin box (1 cm thick) has faces under one preview texel wide: each grid is at least
    2 x 2 texels, the smallest bitmap Mitsuba's textures take (a 5 x 1 emission texture made
    the reference raise), and its texels still tile the part."""
    thin = SceneObject(kind="box", center=(0.0, -0.5, 0.0), size=(0.3, 0.01, 0.01))
    parts = split_mesh(object_mesh(thin, 0))
    density = preset("preview").caustic_texels_per_metre
    grids = [TexelGrid.for_part(p, density) for p in parts]
    assert min(min(g.width, g.height) for g in grids) == 2
    for part, grid in zip(parts, grids):
        np.testing.assert_allclose(grid.texel_area * grid.width * grid.height,
                                   part.uv_size[0] * part.uv_size[1])


@pytest.mark.mitsuba
def test_murky_water_absorbing_more_than_one_per_metre_loads_as_a_medium():
    """Mitsuba reads an "rgb" value as a reflectance in [0, 1], so coefficients above 1/m
    made loading the water's medium raise: they go in as shares of the largest, which is the
    medium's scale, and their product is the scene's absorption."""
    from reference.backend import activate
    from reference.mitsuba_scene import medium_dict

    mi = activate()
    murky = with_overrides(load_scene("pond"), {"water.absorption": [1.5, 0.5, 0.2]})
    params = mi.traverse(mi.load_dict(medium_dict(murky)))
    sigma = params["scale"] * np.asarray(params["sigma_t.value.value"]).ravel()
    np.testing.assert_allclose(sigma, [1.5, 0.5, 0.2], rtol=1e-6)

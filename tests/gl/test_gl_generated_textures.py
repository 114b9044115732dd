"""Textures made by code (compositor.textures): found by name when no file
has it, assigned to a unit a script leaves empty, uploaded as 2D or 3D; a
generator's errors are located, and a file of the name wins."""
from __future__ import annotations

import numpy as np
import pytest
from graph_defs import compositor, material, named, output, program, quad, unit

from compositor import textures
from compositor.errors import CompositorError, GraphError


@pytest.fixture
def generators():
    names = []

    def reg(name, gen, **kw):
        textures.register(name, gen, **kw)
        names.append(name)
    yield reg
    for n in names:
        textures.unregister(n)


def _ramp(request):
    w, h = request.viewport
    px = np.zeros((h, w, 1), np.uint8)
    px[:, :, 0] = (np.arange(w) * 255 // max(w - 1, 1))[None, :]
    return textures.GeneratedTexture(px)


def test_a_unit_naming_a_generated_texture_samples_it(make_resources, generators):
    generators("Ramp", _ramp)
    m = material("T/GenCopy", "T/Copy_fp", unit("Ramp"))
    res = make_resources(m, compositor("G", output(quad("T/GenCopy"))))
    with res.compile(["G"], (4, 2)) as g:
        img = g.render().image
    # one channel reads as luminance (OGRE's PF_L8), sized to the viewport
    np.testing.assert_allclose(img[0, :, 0], [0, 85 / 255, 170 / 255, 1.0], atol=1e-6)
    np.testing.assert_allclose(img[0, :, 1], img[0, :, 0])
    np.testing.assert_allclose(img[0, :, 3], 1.0)


def test_a_generated_3d_texture(make_resources, generators):
    def vol(request):
        px = np.zeros((2, 1, 1, 1), np.uint8)
        px[1] = 255
        return textures.GeneratedTexture(px, kind="3d")

    generators("Vol", vol)
    fp = program("T/Tex3D_fp", "fragment", "tex3d_fp.glsl", named("vol", "int", 0))
    lo = material("T/VolLo", "T/Tex3D_fp", unit("Vol"), params=[named("w", "float", 0.25)])
    hi = material("T/VolHi", "T/Tex3D_fp", unit("Vol"), params=[named("w", "float", 0.75)])
    res = make_resources(fp, lo, hi, compositor("Lo", output(quad("T/VolLo"))),
                         compositor("Hi", output(quad("T/VolHi"))))
    for name, want in (("Lo", 0.0), ("Hi", 1.0)):
        with res.compile([name], (2, 2)) as g:
            assert g.render().image[0, 0, 0] == pytest.approx(want)


def test_assigned_to_an_empty_unit(make_resources, generators):
    generators("Ramp", _ramp)
    m = material("T/EmptyCopy", "T/Copy_fp", unit())
    m.techniques[0].passes[0].texture_units[0].name = "noise"
    res = make_resources(m, compositor("E", output(quad("T/EmptyCopy"))))
    # unassigned: the unit has no texture, an error unless asked to go on
    with pytest.raises(GraphError, match="texture unit 0 has no texture"):
        res.compile(["E"], (4, 1))
    textures.assign("T/EmptyCopy", "noise", "Ramp")
    with res.compile(["E"], (4, 1)) as g:
        assert g.render().image[0, 3, 0] == pytest.approx(1.0)


def test_a_file_of_the_name_wins(make_resources, generators, tmp_path):
    from PIL import Image
    Image.fromarray(np.full((1, 1, 3), 255, np.uint8)).save(tmp_path / "white.png")
    generators("white.png", _ramp)
    m = material("T/White", "T/Copy_fp", unit("white.png"))
    res = make_resources(m, compositor("W", output(quad("T/White"))), locations=[tmp_path])
    with res.compile(["W"], (4, 1)) as g:
        np.testing.assert_allclose(g.render().image[0, 0, :3], 1.0)


def test_neither_file_nor_generator_says_where_it_searched(make_resources):
    m = material("T/Missing", "T/Copy_fp", unit("Nowhere"))
    res = make_resources(m, compositor("M", output(quad("T/Missing"))))
    with pytest.raises(CompositorError, match="texture 'Nowhere' not found.*searched"):
        res.compile(["M"], (2, 2))


@pytest.mark.parametrize("gen, why", [
    (lambda r: 1 / 0, "raised ZeroDivisionError: division by zero"),
    (lambda r: np.zeros((2, 2), np.uint8), "returned ndarray, not a GeneratedTexture"),
    (lambda r: textures.GeneratedTexture(np.zeros((2, 2), np.uint8)),
     "gave pixels of shape \\(2, 2\\)"),
    (lambda r: textures.GeneratedTexture(np.zeros((2, 2, 1), np.int64)),
     "gave pixels of dtype int64"),
])
def test_a_bad_generator_is_a_located_error(make_resources, generators, gen, why):
    generators("Bad", gen)
    m = material("T/BadGen", "T/Copy_fp", unit("Bad"))
    res = make_resources(m, compositor("X", output(quad("T/BadGen"))))
    with pytest.raises(CompositorError, match=f"texture generator 'Bad' {why}") as info:
        res.compile(["X"], (2, 2))
    assert info.value.loc == m.techniques[0].passes[0].texture_units[0].loc

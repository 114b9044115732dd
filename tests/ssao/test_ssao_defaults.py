"""The fetch declarations and the sheet's reference radius take the SSAO
defaults from the compiled materials, the one place they live: editing a
default in a copy of the scripts changes what they use."""
from __future__ import annotations

import shutil
from pathlib import Path

import pytest

from compositor.api import Resources
from compositor.ssao.fetches import filter_fetches, technique_fetches
from compositor.ssao.sheet import reference_radius

ROOT = Path(__file__).resolve().parents[2]


def _edit(path: Path, old: str, new: str) -> None:
    text = path.read_text()
    assert text.count(old) == 1, (path.name, old)
    path.write_text(text.replace(old, new))


def _main(catalog, technique):
    return next(pf for pf in technique_fetches(technique, catalog)
                if pf.material == f"SSAO/{technique}")


@pytest.fixture(scope="module")
def edited(tmp_path_factory):
    """The project's scripts with three defaults changed (shaders and media
    found in the project's own folders)."""
    mats = tmp_path_factory.mktemp("scripts") / "materials"
    shutil.copytree(ROOT / "materials", mats)
    ssao = mats / "SSAO"
    _edit(ssao / "SSAO.material", "set $sampleLengthWorldSpace 2\n",
          "set $sampleLengthWorldSpace 3\n")
    _edit(ssao / "HorizonBased.material", "param_named cNumDirections float 4 ",
          "param_named cNumDirections float 6 ")
    _edit(ssao / "SSAOPost.material", "param_named cNormalTolerance float 0.1 ",
          "param_named cNormalTolerance float 0 ")
    res = Resources.from_paths(mats, ROOT / "shaders", ROOT / "media")
    return res.catalog


@pytest.fixture(scope="module")
def shipped():
    return Resources.from_cfg().catalog


def test_counts_follow_the_materials(shipped, edited):
    assert _main(shipped, "HorizonBased").count("depth") == 1 + 4 * 7
    assert _main(edited, "HorizonBased").count("depth") == 1 + 6 * 7
    # a --set still wins over the material
    hb = next(pf for pf in technique_fetches("HorizonBased", edited, {"cNumDirections": 2})
              if pf.material == "SSAO/HorizonBased")
    assert hb.count("depth") == 1 + 2 * 7


def test_radius_follows_the_materials(shipped, edited):
    def disk(catalog):
        return next(f.spread_px for f in _main(catalog, "HemisphereMC").fetches
                    if f.pattern == "disk")

    assert disk(edited) == pytest.approx(1.5 * disk(shipped))
    assert reference_radius(shipped) == 2.0
    assert reference_radius(edited) == 3.0
    assert reference_radius(edited, [("cSampleLengthWorldSpace", 0.5)]) == 0.5


def test_filter_follows_the_materials(shipped, edited):
    def normals(catalog):
        return filter_fetches("EdgeAwareFilter", catalog)[0].count("normal")

    # the filter gathers every quad's normals whatever the tolerance (the
    # centre's normal comes from its quad; a uniform's value removes no
    # gather): 9 quads x the normal's two channels, shipped or edited
    assert normals(shipped) == normals(edited) == 18

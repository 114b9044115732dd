"""The numerical-stability sweep: its pieces, and the quick sweep over every chain.

The quick sweep (``compositor stability --quick``: the extremes of every
group at 64x48) runs once per module over every technique x filter; each
test then asserts on its records, so a failure names the case and chain.
"""
from __future__ import annotations

import json
import math

import numpy as np
import pytest

from compositor.api import Resources
from compositor.cli import main
from compositor.eval import stability_scenes as ss
from compositor.eval.params import chain_params
from compositor.eval.radius import RadiusSpec
from compositor.eval.stability import (ERROR_MARGIN, MOVE_FRACTION, TEMPORAL_FRAMES,
                                       StabilityRecord, SweepSettings, _allowance, count_bad,
                                       format_table, frame_cameras, history_nonfinite,
                                       history_textures, markdown_summary, masked_rmse,
                                       max_viewport, moved_camera, run_sweep)
from compositor.eval.stability_cases import (CHAINS, NOMINAL, Case, cases, scene_builders,
                                             select)
from compositor.ssao.choices import FILTERS, TECHNIQUES


@pytest.fixture(scope="module")
def res():
    r = Resources.from_cfg()
    yield r
    r.release()


@pytest.fixture(scope="module")
def quick(res):
    """The quick sweep over every technique and filter and issue 13's chains
    (no disk cache: the module-scoped run must not write into the user's cache)."""
    chosen = select(cases(), quick=True)
    settings = SweepSettings.quick()
    settings.cache = False
    return chosen, run_sweep(res, chosen, TECHNIQUES, FILTERS, settings, chains=CHAINS)


def _show(records) -> str:
    return "\n" + format_table(records)


# -- the quick sweep ------------------------------------------------------------

def test_quick_sweep_passes_every_case(quick):
    _, result = quick
    assert result.records, "the sweep produced nothing"
    assert not result.failed, _show(result.failed)


def test_no_nan_inf_or_out_of_range_anywhere(quick):
    _, result = quick
    bad = [r for r in result.records if r.nan or r.inf or r.out_of_range]
    assert not bad, _show(bad)


def test_every_chain_ran_every_case_that_applies(quick, res):
    chosen, result = quick
    got: dict[str, set] = {}
    for r in result.records:
        if r.filter:
            got.setdefault(r.case, set()).add((r.technique, r.filter))
    # a case applies where the whole chain has its uniforms (a filter's too)
    params = {(t, f): set(chain_params(res.plan(f"SSAO/{t}/{f}", (64, 48))))
              for t in TECHNIQUES for f in FILTERS}
    assert "cSampleCount" in params["HemisphereMC", "NoFilter"]
    assert "cNumSteps" in params["HorizonBased", "NoFilter"]
    for c in chosen:
        expected = {(t, f) for t in TECHNIQUES for f in FILTERS
                    if (not c.only or t in c.only) and set(c.requires) <= params[t, f]}
        assert expected and got.get(c.name) == expected, c.name
    # the groups the issue names are all in the quick sweep
    groups = {c.group for c in chosen}
    assert groups >= {"nominal", "radius", "near-far", "grazing", "background",
                      "discontinuity", "normals", "float16", "samples", "viewport",
                      "screen-radius", "crytek-scaling"}


def test_errors_are_measured_where_a_reference_exists(quick):
    _, result = quick
    for r in result.records:
        if r.case == "no geometry":
            assert r.error is None and r.bound is None and r.reference == "ray-traced"
        elif r.reference == "ray-traced":
            assert r.error is not None and math.isfinite(r.error), r
            assert 0.0 <= r.error <= 1.0
        else:
            assert r.reference.startswith("compare: ") and r.error is not None


def test_open_planes_stay_open_at_grazing_angles(quick):
    """An open plane has AO 1: every chain must keep it within a few hundredths,
    up to 89.9 degrees (tangent-plane tests, plane-corrected depth)."""
    _, result = quick
    grazing = [r for r in result.records if r.group == "grazing"]
    assert grazing
    worst = max(grazing, key=lambda r: r.error)
    assert worst.error < 0.03, _show([worst])
    # growth is measured against the plane seen face on, which is exact
    assert all(r.bound == pytest.approx(ERROR_MARGIN) for r in grazing
               if r.case != "grazing 0 deg")
    assert {r.case for r in grazing} >= {"grazing 0 deg", "grazing 80 deg", "grazing 89.9 deg"}


def test_radius_below_a_pixel_finds_nothing_to_invent(quick):
    """At r = 1e-4 (and 1e-4 of the screen) the sampling techniques see only
    their own pixel: they must answer (nearly) 1, as the reference does."""
    _, result = quick
    for r in result.records:
        if r.case in ("radius 0.0001", "screen radius 0.0001") and r.technique in (
                "Crytek", "HemisphereMC", "HorizonBased", "Volumetric"):
            assert r.error <= r.trivial + 0.02, _show([r])


def test_crytek_iterative_scaling_matches_the_closed_form(quick):
    _, result = quick
    pairs = [r for r in result.records if r.case.endswith("iterative - closed")]
    assert {r.filter for r in pairs} == set(FILTERS)
    for r in pairs:
        assert r.technique == "Crytek" and r.passed, _show([r])
        assert r.bound == pytest.approx(2 * 2.0 / 256)
        assert "mean |diff|" in r.note


def test_bounds_allow_the_chain_its_baseline_error(quick):
    """The bound is max(trivial, the chain's error on the baseline case,
    noise) + margin: check it against the records themselves."""
    chosen, result = quick
    by = {c.name: c for c in chosen}
    error = {(r.case, r.technique, r.filter): r.error for r in result.records}
    for r in result.records:
        if r.bound is None or r.reference != "ray-traced":
            continue
        case = by[r.case]
        expected = [r.trivial]
        if case.baseline:
            expected.append(error[(case.baseline, r.technique, r.filter)])
        if case.samples:
            expected.append(0.5 / math.sqrt(case.samples))
        assert r.bound == pytest.approx(max(expected) + ERROR_MARGIN), r
        if r.case == "samples 1":
            assert r.bound >= 0.5 + ERROR_MARGIN - 1e-9     # one sample's noise


def test_max_viewport_case_uses_the_gl_limit(quick, res):
    _, result = quick
    limit = res.context.limits.max_texture_size
    rows = [r for r in result.records if r.case == "viewport max width"]
    assert rows and all(r.size[0] == limit and 1 <= r.size[1] < limit for r in rows)
    assert result.viewport is not None and result.viewport.wide == rows[0].size
    assert result.viewport.full_square_bytes > result.viewport.budget_bytes


# -- the pieces -----------------------------------------------------------------

def test_count_bad_counts_each_kind_once():
    img = np.ones((4, 5, 4), np.float32)
    img[0, 0, 0] = np.nan
    img[0, 1, 1] = np.inf
    img[0, 2, 2] = -np.inf
    img[1, 0, 0] = 1.5
    img[1, 1, 0] = -1e-7
    img[2, 2, 3] = np.nan            # alpha is not AO: not counted
    assert count_bad(img) == (1, 2, 2)
    assert count_bad(np.zeros((3, 3), np.float32)) == (0, 0, 0)


def test_masked_rmse_ignores_background_and_scores_nan_as_worst():
    ref = np.full((4, 4), 0.8, np.float32)
    ref[0] = np.nan
    ao = np.full((4, 4), 0.7, np.float32)
    ao[0] = 123.0                    # background: ignored
    assert masked_rmse(ao, ref) == pytest.approx(0.1)
    ao[1, 1] = np.nan                # inside: the worst answer, 0 for a reference >= 0.5
    assert masked_rmse(ao, ref) > 0.1
    assert masked_rmse(ao, np.full((4, 4), np.nan)) is None


def test_allowance_is_the_largest_of_trivial_baseline_and_noise():
    c = Case("x", "samples", "cornell", samples=4)
    assert _allowance(c, 0.1, 0.2) == pytest.approx(0.25)      # 1 / (2 sqrt 4)
    assert _allowance(Case("y", "g", "cornell"), 0.3, 0.2) == pytest.approx(0.3)
    assert _allowance(Case("b", "g", "cornell", baseline=None), 0.1, 0.9) == \
        pytest.approx(0.1)
    assert _allowance(c, None, 0.2) is None


def test_case_catalogue_is_consistent():
    every = cases()
    names = [c.name for c in every]
    assert len(names) == len(set(names))
    builders = scene_builders()
    for c in every:
        assert c.scene in builders, c.name
        for before in (c.compare_to, c.baseline):
            if before:
                assert names.index(before) < names.index(c.name), c.name
    radii = [c.radius.value for c in every if c.group == "radius"]
    assert min(radii) == 1e-4 and max(radii) == 1e4
    screen = [c.radius.value for c in every if c.group == "screen-radius"]
    assert min(screen) <= 1e-4 and max(screen) > 1.0
    counts = [dict(c.params)["cSampleCount"] for c in every
              if "cSampleCount" in dict(c.params) and c.group == "samples"]
    assert min(counts) == 1 and max(counts) == 256
    # selection keeps what a comparison needs, and the nominal baseline
    picked = select(every, names=["iterative - closed", "screen radius 10"])
    got = [c.name for c in picked]
    assert NOMINAL in got and "screen radius 0.06" in got
    assert all(c.compare_to in got for c in picked if c.compare_to)
    assert all(c.baseline in got for c in picked if c.baseline)


def test_max_viewport_fits_the_budget(res):
    chains = ["SSAO/GBuffer,SSAO/UnsharpMask,SSAO/Post/CrossBilateralFilter"]
    info = max_viewport(res, chains, 64 << 20)
    w, h = info.wide
    assert w == res.context.limits.max_texture_size and info.tall == (h, w)
    assert w * h * info.bytes_per_pixel <= info.budget_bytes
    assert w * (h + 1) * info.bytes_per_pixel > info.budget_bytes or h == w
    assert info.full_square_bytes == int(w * w * info.bytes_per_pixel)
    assert "GiB" in info.describe()


# -- scenes ---------------------------------------------------------------------

def test_grazing_plane_camera_angle():
    for angle in (0.0, 60.0, 89.9):
        scene = ss.grazing_plane(angle)
        cam = scene.camera
        axis = np.subtract(cam.target, cam.position)
        axis /= np.linalg.norm(axis)
        assert math.degrees(math.acos(-axis[1])) == pytest.approx(angle, abs=1e-9)
        lo, hi = scene.bounds()
        assert hi[0] > 40.0 * max(1.0, math.tan(math.radians(angle)))
    with pytest.raises(ValueError):
        ss.grazing_plane(90.0)


def test_broken_normals_and_the_obj_round_trip():
    room = ss.cornell()
    zero = ss.broken_normals(room, "zero")
    assert all(not m.normals.any() for m in zero.meshes)
    assert all(m.normals.any() for m in room.meshes)           # the original is untouched
    flipped = ss.through_obj(ss.broken_normals(room, "flipped"))
    # load_mesh keeps authored (flipped) normals: they point away from the room's inside
    n_before = np.concatenate([-m.normals for m in room.meshes])
    n_after = np.concatenate([m.normals for m in flipped.meshes])
    assert n_after.shape == n_before.shape
    np.testing.assert_allclose(np.sort(n_after, axis=0), np.sort(n_before, axis=0), atol=1e-6)
    repaired = ss.through_obj(zero)        # zero normals are repaired on load
    assert all(np.allclose(np.linalg.norm(m.normals, axis=1), 1.0, atol=1e-5)
               for m in repaired.meshes)
    assert flipped.camera == room.camera


def test_wide_camera_keeps_the_horizontal_field_of_view():
    cam = ss.cornell().camera
    wide = ss.wide_camera(cam, (16384, 4))
    t = math.tan(math.radians(wide.fovy) / 2) * 16384 / 4
    assert t == pytest.approx(math.tan(math.radians(cam.fovy) / 2) * 4 / 3)
    assert ss.wide_camera(cam, (400, 300)) == cam


def test_scaled_scene_keeps_the_view():
    room = ss.cornell()
    big = ss.scaled(room, 1e3)
    lo, hi = big.bounds()
    lo0, hi0 = room.bounds()
    np.testing.assert_allclose(hi - lo, 1e3 * (hi0 - lo0), rtol=1e-6)
    assert big.camera.near == pytest.approx(1e3 * room.camera.near)
    assert big.camera.fovy == room.camera.fovy


# -- the command ----------------------------------------------------------------

def test_stability_command_json(capsys):
    rc = main(["stability", "--quick", "--json", "--no-progress", "--no-cache",
               "--techniques", "Crytek", "--filters", "NoFilter",
               "--group", "crytek-scaling"])
    out = json.loads(capsys.readouterr().out)
    assert rc == 0 and out["failed"] == 0
    recs = out["cases"]
    assert {r["case"] for r in recs} >= {"nominal", "crytek n 256 s0 1e-06 iterative - closed"}
    for r in recs:
        assert {"technique", "filter", "case", "nan", "inf", "out_of_range",
                "error"} <= set(r)
        assert r["technique"] == "Crytek" and r["filter"] == "NoFilter"
        assert r["nan"] == r["inf"] == r["out_of_range"] == 0


def test_stability_command_table_and_markdown(tmp_path, capsys):
    md = tmp_path / "stability.md"
    rc = main(["stability", "--quick", "--no-progress", "--no-cache",
               "--techniques", "HemisphereMC", "--filters", "BoxFilter",
               "--case", "grazing 89.9", "-o", str(md)])
    text = capsys.readouterr().out
    assert rc == 0
    assert "grazing 89.9 deg" in text and "HemisphereMC" in text and "0 failed" in text
    body = md.read_text()
    assert "| grazing 89.9 deg |" in body and "# Numerical stability" in body


def test_stability_command_lists_and_rejects(capsys):
    assert main(["stability", "--list", "--quick"]) == 0
    listing = capsys.readouterr().out
    assert "viewport max width" in listing and "[quick]" in listing
    assert main(["stability", "--group", "nope"]) == 2
    assert "no such group" in capsys.readouterr().err
    assert main(["stability", "--quick", "--techniques", "Nope", "--case", "nominal"]) == 2
    assert "unknown SSAO technique 'Nope'" in capsys.readouterr().err


def test_failed_record_fails_the_command(monkeypatch, capsys):
    """A failing case makes the exit status 1 and names the case."""
    import compositor.eval.stability as stab

    real = stab._judge_one

    def broken(*a, **kw):
        rec = real(*a, **kw)
        if rec is not None:
            rec.nan, rec.passed = 7, False
        return rec

    monkeypatch.setattr(stab, "_judge_one", broken)
    rc = main(["stability", "--quick", "--no-progress", "--no-cache", "--techniques",
               "Volumetric", "--filters", "NoFilter", "--case", "viewport 1x1"])
    assert rc == 1
    assert "FAILED: viewport 1x1: Volumetric / NoFilter: nan 7" in capsys.readouterr().err


def test_markdown_summary_totals():
    recs = [StabilityRecord("T", "F", "a", "g", 0, 0, 0, 0.1, 0.2, True, (4, 4), "ray-traced"),
            StabilityRecord("T", "G", "a", "g", 2, 0, 1, 0.3, 0.2, False, (4, 4), "ray-traced")]

    class R:
        records = recs

    text = markdown_summary(R(), [Case("a", "g", "cornell", what="w")])
    assert "| a | w | 2 | 2 | 0 | 1 | 0.1000..0.3000 | 0.200 | 1 |" in text


def test_radius_spec_params():
    assert RadiusSpec.world(3.0).technique_params() == {"cSampleInScreenspace": 0.0,
                                                         "cSampleLengthWorldSpace": 3.0}
    assert RadiusSpec.screen(0.1).technique_params() == {"cSampleInScreenspace": 1.0,
                                                          "cSampleLengthScreenSpace": 0.1}


# -- script variants ------------------------------------------------------------

def test_float16_variant_is_derived_from_the_real_gbuffer(res):
    from compositor.eval.variants import FLOAT16_DEPTH_EPSILON, FLOAT16_OF, float16_gbuffer, \
        variant_resources

    lib = res.libraries["General"]
    real = lib.compositors["SSAO/GBuffer"].techniques[0].textures
    mrt = next(t for t in real if t.name == "mrt")
    half = float16_gbuffer(lib)
    new = next(t for t in half.compositors["SSAO/GBuffer"].techniques[0].textures
               if t.name == "mrt")
    assert len(new.formats) == len(mrt.formats) >= 2
    assert any(f.startswith("PF_FLOAT32") for f in mrt.formats)         # untouched
    assert list(new.formats) == [FLOAT16_OF.get(f, f) for f in mrt.formats]
    assert not any(f.startswith("PF_FLOAT32") for f in new.formats)
    assert new.loc == mrt.loc and new.scope == mrt.scope
    prog = half.programs["SSAO/Crytek_fp"]
    assert prog.defines["SSAO_DEPTH_EPSILON"] == FLOAT16_DEPTH_EPSILON
    assert "SSAO_DEPTH_EPSILON" not in lib.programs["SSAO/Crytek_fp"].defines
    assert "SSAO_DEPTH_EPSILON" not in half.programs["SSAO/GBuffer_vp"].defines
    # the graph built from it really allocates half floats
    with variant_resources(res, float16_gbuffer) as vres:
        plan = vres.plan("SSAO/HemisphereMC/NoFilter", (8, 8))
        surfaces = [s for s in plan.surfaces if s.texture.key == "SSAO/GBuffer:mrt"
                    and s.needed and s.index >= 0]
        assert surfaces and all(s.desc.storage.endswith("16f") for s in surfaces)


def test_crease_rings_variant_sets_the_define(res):
    from compositor.eval.variants import crease_rings

    lib = crease_rings(5)(res.libraries["General"])
    assert lib.programs["SSAO/CreaseShading_fp"].defines["CREASE_RINGS"] == "5"
    assert "CREASE_RINGS" not in lib.programs["SSAO/Crytek_fp"].defines


def test_the_new_options_are_in_the_sweep(quick):
    """Issue 13's options (the shared sequence, the edge filter's normal edge
    and linear fit) ran, on the chains that have them, and passed."""
    _, result = quick
    names = {r.case for r in result.records}
    shared = [n for n in names if n.startswith("shared sequence")]
    edge = [n for n in names if n.startswith("edge filter:")]
    assert shared and edge
    for r in result.records:
        if not r.filter:                  # issue 13's chains: GTAO's, most with the edge filter
            assert r.technique in {c.label for c in CHAINS}, r
            continue
        if r.case in shared:
            assert r.technique in ("GTAO", "VisibilityBitmask", "VisibilityBitmaskBackFaces")
        if r.case in edge:
            assert r.filter == "EdgeAwareFilter", r
    mine = [r for r in result.records if r.case in shared + edge]
    assert len(mine) >= 2 * 3 * 5 + 2 * 9
    assert all(r.passed and not (r.nan or r.inf or r.out_of_range) for r in mine), _show(mine)


# -- issue 13's chains ------------------------------------------------------------

TEMPORAL = [c for c in CHAINS if "Temporal" in c.chain]


def test_the_chains_ran_every_case_that_applies(quick, res):
    """Each of issue 13's chains ran on every quick case whose uniforms it
    has (the Crytek-only and CreaseShading-only cases apart), and passed."""
    chosen, result = quick
    assert len(TEMPORAL) == 6
    assert any("HalfResFiltered" in c.chain for c in CHAINS)      # the /AnySize filter
    for c in CHAINS:
        recs = {r.case: r for r in result.records if r.technique == c.label}
        params = set(chain_params(res.plan(c.chain, (64, 48))))
        expected = {k.name for k in chosen
                    if not k.only and set(k.requires) <= params}
        assert set(recs) == expected, c.label
        assert {"nominal", "near 1e-3 far 1e3", "zero normals", "float16 scale 1e4",
                "viewport 1x1", "viewport max width", "grazing 89.9 deg"} <= set(recs)
        bad = [r for r in recs.values() if not r.passed or r.nan or r.inf or r.out_of_range
               or r.history]
        assert not bad, _show(bad)


def test_chains_with_a_history_run_several_frames(quick):
    _, result = quick
    for c in CHAINS:
        recs = [r for r in result.records if r.technique == c.label]
        frames = {r.frames for r in recs}
        assert frames == ({TEMPORAL_FRAMES} if c in TEMPORAL else {1}), c.label
    assert all(r.frames == 1 for r in result.records if r.filter)


def test_the_temporal_chains_bounds_are_their_own_nominal_error(quick):
    """A temporal chain's error is its last frame's, after the move and back;
    its bound allows its own error on the nominal case, as for the cells."""
    _, result = quick
    error = {(r.case, r.technique): r.error for r in result.records if not r.filter}
    for c in TEMPORAL:
        nominal = error[("nominal", c.label)]
        assert nominal is not None and 0.0 < nominal < 0.3
        for r in result.records:
            if r.technique == c.label and r.case == "zero normals":
                assert r.bound == pytest.approx(max(r.trivial, nominal) + ERROR_MARGIN)


def test_history_textures_are_the_surfaces_read_before_written(res):
    assert history_textures(res.plan(TEMPORAL[0].chain, (64, 48))) == \
        ["SSAO/Post/Temporal/RatioOfSums:history"]
    assert history_textures(res.plan(TEMPORAL[2].chain, (64, 48))) == \
        ["SSAO/Post/Temporal:history"]
    assert history_textures(res.plan("SSAO/GTAO/EdgeAwareFilter", (64, 48))) == []


def test_the_frames_move_the_camera_and_come_back():
    cam = ss.cornell().camera
    cams = frame_cameras(cam)
    assert len(cams) == TEMPORAL_FRAMES
    assert cams[0] == cams[1] == cams[3] == cam and cams[2] != cam
    moved = cams[2]
    shift = np.subtract(moved.position, cam.position)
    np.testing.assert_allclose(np.subtract(moved.target, cam.target), shift)
    dist = np.linalg.norm(np.subtract(cam.target, cam.position))
    height = 2 * dist * np.tan(np.radians(cam.fovy) / 2)
    assert np.linalg.norm(shift) == pytest.approx(MOVE_FRACTION * height)
    assert abs(np.dot(shift, cam.basis()[2])) < 1e-9        # sideways: no dolly
    # the widest field of view moves at most a tenth of the distance
    wide = cam.with_(fovy=170.0)
    assert np.linalg.norm(np.subtract(moved_camera(wide).position, wide.position)) == \
        pytest.approx(MOVE_FRACTION * dist)


@pytest.mark.parametrize("chain", [c.chain for c in TEMPORAL[::2]])
def test_a_nan_in_the_history_is_counted_and_not_carried(res, chain):
    """What the sweep counts is the history texture itself; and the temporal
    passes drop a broken history (the pixel restarts), so a NaN written into
    it once is gone from the next frame's history and output."""
    scene = ss.cornell()
    with res.compile(chain, (64, 48), timing="off") as g:
        keys = history_textures(g.plan)
        g.render(scene)
        frame = g.render(scene)
        assert history_nonfinite(frame, keys) == 0
        tex = g.executor.segment_texture(g.plan.texture(keys[0]).surfaces[0].segments[-1])
        w, h = tex.size
        tex.write(np.full((h, w, tex.components), np.nan, np.float32).tobytes())
        assert history_nonfinite(frame, keys) == h * w * tex.components
        after = g.render(scene)
        assert history_nonfinite(after, keys) == 0
        assert count_bad(np.asarray(after.image)) == (0, 0, 0)


def test_stability_command_chains_options(capsys):
    rc = main(["stability", "--quick", "--json", "--no-progress", "--no-cache",
               "--techniques", "GTAO", "--filters", "NoFilter", "--case", "viewport 3x2",
               "--chain", TEMPORAL[0].chain])
    out = json.loads(capsys.readouterr().out)
    assert rc == 0 and out["failed"] == 0
    chain = {r["case"]: r for r in out["cases"] if r["technique"] == TEMPORAL[0].chain}
    assert set(chain) == {"viewport 3x2", "nominal"}          # with its baseline case
    for r in chain.values():
        assert r["filter"] == "" and r["frames"] == TEMPORAL_FRAMES and r["history"] == 0
    # --techniques alone leaves the default chains out
    assert main(["stability", "--quick", "--json", "--no-progress", "--no-cache",
                 "--techniques", "GTAO", "--filters", "NoFilter",
                 "--case", "viewport 3x2"]) == 0
    assert all(r["filter"] for r in json.loads(capsys.readouterr().out)["cases"])
    # a chain that does not build is refused before the sweep, as evaluate's --chain
    assert main(["stability", "--quick", "--case", "nominal", "--chain", "SSAO/Nope"]) == 1
    err = capsys.readouterr().err
    assert "unknown compositor 'SSAO/Nope'" in err and len(err.strip().splitlines()) == 1
    assert main(["stability", "--quick", "--no-chains", "--chain", TEMPORAL[0].chain]) == 2
    assert "--chain and --no-chains" in capsys.readouterr().err


@pytest.mark.parametrize("chain, accum", [
    (TEMPORAL[0].chain, "SSAO/Post/Temporal/RatioOfSums:accum"),
    (TEMPORAL[2].chain, "SSAO/Post/Temporal:accum")])
def test_the_moved_frame_reprojects_the_history(res, chain, accum):
    """The sweep's frames exercise the history: a still frame 2 accumulates
    every pixel, the move keeps most pixels' history (reprojected) and
    restarts the uncovered ones, and the way back reprojects again."""
    scene = ss.cornell()
    counts = []
    with res.compile(chain, (64, 48), timing="off", keep=[accum]) as g:
        for cam in frame_cameras(scene.camera):
            a = g.render(scene, cam).texture(accum)
            geo = a[..., 2] > 0.0
            counts.append(a[..., 1][geo])
    assert np.all(counts[0] == 1.0) and np.all(counts[1] == 2.0)
    moved = counts[2]
    assert np.mean(moved == 3.0) > 0.9 and np.any(moved == 1.0)      # kept and uncovered
    assert np.mean(counts[3] >= 3.0) > 0.9

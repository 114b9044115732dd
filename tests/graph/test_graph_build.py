"""The render graph without GL: emission, input previous, scopes, culling,
lifetimes and sharing, on definitions built in Python."""
from __future__ import annotations

import pytest
from graph_defs import (LOCATIONS, clear, compositor, library, output, quad, ref, scene_pass,
                        target, tex)

from compositor.defs.model import ChainDef, ChainEntryDef
from compositor.errors import SourceLoc
from compositor.frontend import BuildOptions, Catalog, build_graph
from compositor.graph import describe, to_dot
from compositor.frontend.payloads import SCENE_COMPOSITOR
from compositor.graph.model import OUTPUT, Persistence
from compositor.resource_groups import ResourceConfig

SIZE = (64, 32)


def catalog(*defs) -> Catalog:
    cfg = ResourceConfig.from_paths(LOCATIONS)
    return Catalog(library(*defs), cfg.groups)


def build(cat: Catalog, chain, size=SIZE, **kw):
    return build_graph(cat, chain, size, BuildOptions(**kw))


def names(graph, live=True):
    return [p.name for p in graph.passes if p.culled != live]


def surface(graph, name):
    return next(s for s in graph.surfaces if s.name == name)


# -- emission --------------------------------------------------------------

def test_empty_chain_is_the_plain_scene():
    g = build(catalog(), [])
    assert [p.type for p in g.passes] == ["clear", "render_scene"]
    assert all(p.target == OUTPUT and p.compositor == SCENE_COMPOSITOR for p in g.passes)
    assert g.passes[0].payload.colour is None          # the scene's background
    assert not g.culled_passes


def test_input_previous_of_first_compositor_inlines_the_scene():
    c = compositor("A", target("rt", input="previous"),
                   output(quad("T/Copy", (0, "rt"))), textures=[tex("rt", "PF_BYTE_RGBA")])
    g = build(catalog(c), ["A"])
    kinds = [(p.type, p.target) for p in g.live_passes]
    assert kinds == [("clear", "A:rt"), ("render_scene", "A:rt"), ("render_quad", OUTPUT)]
    assert g.passes[0].name == f"{SCENE_COMPOSITOR}:output#0:clear->A:rt"
    # A scene render gets a depth buffer; the quad target does not need one.
    assert surface(g, "A:rt.depth").needed
    assert g.output.depth is None


def test_input_previous_inlines_the_previous_output_passes():
    a = compositor("A", output(quad("T/Gradient")))
    b = compositor("B", target("rt", input="previous"), output(quad("T/Copy", (0, "rt"))),
                   textures=[tex("rt")])
    g = build(catalog(a, b), ["A", "B"])
    live = names(g)
    assert live == ["A:output#0:render_quad->B:rt", "B:output#0:render_quad"]
    # No scene pass at all: A's output never asked for its previous.
    assert not any(p.type == "render_scene" for p in g.passes)


def test_output_of_a_compositor_nobody_takes_is_reported():
    a = compositor("A", output(quad("T/Gradient")))
    b = compositor("B", output(quad("T/Fill")))
    g = build(catalog(a, b), ["A", "B"])
    assert names(g) == ["B:output#0:render_quad"]
    assert len(g.never_emitted) == 1
    assert "no target of 'B' has 'input previous'" in g.never_emitted[0].reason
    d = describe(g)
    assert {p["name"] for p in d["passes"] if p["culled"]} == {"A:output#0:render_quad"}


def test_two_targets_with_input_previous_get_the_output_twice():
    a = compositor("A", output(quad("T/Gradient")))
    b = compositor("B", target("x", input="previous"), target("y", input="previous"),
                   output(quad("T/Add", (0, "x"), (1, "y"))), textures=[tex("x"), tex("y")])
    g = build(catalog(a, b), ["A", "B"])
    assert names(g) == ["A:output#0:render_quad->B:x", "A:output#0:render_quad->B:y",
                        "B:output#0:render_quad"]


def test_chain_from_script_def_skips_disabled_entries():
    a = compositor("A", output(quad("T/Gradient")))
    b = compositor("B", output(quad("T/Fill")))
    cat = catalog(a, b)
    chain = ChainDef("MyChain", [ChainEntryDef("A"), ChainEntryDef("B", enabled=False)])
    cat.chains["MyChain"] = chain
    assert build(cat, "MyChain").chain == ["A"]
    assert build(cat, chain).chain_name == "MyChain"
    assert build(cat, "A,B").chain == ["A", "B"]


def test_same_compositor_twice_gets_distinct_instances():
    a = compositor("A", target("rt", input="previous"), output(quad("T/Copy", (0, "rt"))),
                   textures=[tex("rt")])
    g = build(catalog(a), ["A", "A"])
    assert g.chain == ["A", "A#2"]
    assert {t.key for t in g.textures} >= {"A:rt", "A#2:rt"}


# -- texture_ref and scopes -----------------------------------------------

def gbuffer_like():
    gb = compositor("G", target("mrt", clear(), scene_pass()),
                    textures=[tex("mrt", "PF_FLOAT32_RGBA", "PF_FLOAT32_RGBA", scope="chain"),
                              tex("occ", "PF_FLOAT32_R", scope="chain")])
    tech = compositor("T", target("occ", quad("T/Copy", (0, "mrt", 1))),
                      textures=[], refs=[ref("occ", "G", "occ"), ref("mrt", "G", "mrt")])
    post = compositor("P", output(quad("T/Copy", (0, "occ"))), refs=[ref("occ", "G", "occ")])
    return gb, tech, post


def test_texture_ref_reaches_chain_scope_textures_of_earlier_compositors():
    g = build(catalog(*gbuffer_like()), ["G", "T", "P"])
    assert [p.type for p in g.live_passes] == ["clear", "render_scene", "render_quad",
                                                 "render_quad"]
    assert g.passes[2].target == "G:occ"
    assert g.live_passes[-1].reads[0].surface.name == "G:occ"


def test_texture_ref_to_a_later_compositor_names_its_line():
    gb, tech, post = gbuffer_like()
    with pytest.raises(Exception) as info:
        build(catalog(gb, tech, post), ["T", "G", "P"])
    e = info.value
    assert type(e).__name__ == "GraphError"
    assert e.loc == tech.techniques[0].texture_refs[0].loc
    assert "comes later in the chain" in e.message


def test_texture_ref_to_a_compositor_not_in_the_chain():
    gb, tech, post = gbuffer_like()
    with pytest.raises(Exception) as info:
        build(catalog(gb, tech, post), ["T", "P"])
    assert "is not in the chain" in info.value.message
    assert info.value.loc.line > 0


def test_texture_ref_to_local_texture_is_an_error():
    a = compositor("A", target("rt", quad("T/Gradient")), textures=[tex("rt")])
    r = ref("x", "A", "rt")
    b = compositor("B", output(quad("T/Copy", (0, "x"))), refs=[r])
    with pytest.raises(Exception) as info:
        build(catalog(a, b), ["A", "B"])
    assert "local_scope" in info.value.message and info.value.loc == r.loc


def test_texture_ref_to_unknown_texture_suggests():
    gb, _, _ = gbuffer_like()
    r = ref("occ", "G", "ocl")
    b = compositor("B", output(quad("T/Copy", (0, "occ"))), refs=[r])
    with pytest.raises(Exception) as info:
        build(catalog(gb, b), ["G", "B"])
    assert "has no texture 'ocl'" in info.value.message and "did you mean 'occ'" in \
        info.value.message
    assert info.value.loc == r.loc


def test_global_scope_texture_of_a_compositor_outside_the_chain():
    producer = compositor("Prod", target("g", quad("T/Gradient")),
                          textures=[tex("g", scope="global")])
    consumer = compositor("Cons", output(quad("T/Copy", (0, "g"))), refs=[ref("g", "Prod", "g")])
    g = build(catalog(producer, consumer), ["Cons"])
    s = surface(g, "Prod:g")
    assert s.persistence is Persistence.GLOBAL_SCOPE
    assert s.persistent_reason.startswith("global_scope")
    assert s.needed


def test_content_type_compositor_units_read_chain_textures():
    from graph_defs import material, unit
    m = material("T/ReadOcc", "T/Copy_fp", unit(compositor_ref=("G", "occ")))
    gb, tech, _ = gbuffer_like()
    post = compositor("P", output(quad("T/ReadOcc")))
    g = build(catalog(gb, tech, post, m), ["G", "T", "P"])
    last = g.live_passes[-1]
    assert last.payload.passes[0].units[0].version.surface.name == "G:occ"
    assert not g.culled_passes


# -- culling ---------------------------------------------------------------

def test_unused_branch_is_culled_and_not_allocated():
    c = compositor("A",
                   target("used", quad("T/Gradient")),
                   target("unused", quad("T/Fill")),
                   target("unused2", quad("T/Copy", (0, "unused"))),
                   output(quad("T/Copy", (0, "used"))),
                   textures=[tex("used"), tex("unused"), tex("unused2", "PF_BYTE_RGBA")])
    g = build(catalog(c), ["A"])
    culled = {p.name: p.reason for p in g.culled_passes}
    assert set(culled) == {"A:unused#0:render_quad", "A:unused2#0:render_quad"}
    assert "only culled passes read" in culled["A:unused#0:render_quad"]
    assert "nothing reads" in culled["A:unused2#0:render_quad"]
    assert not surface(g, "A:unused").needed and not surface(g, "A:unused2").needed
    assert g.allocated_bytes() == 64 * 32 * 16
    assert g.declared_bytes() == 64 * 32 * (16 + 16 + 4)


def test_mrt_surface_nobody_samples_is_not_allocated_and_masked():
    c = compositor("G", target("mrt", clear(), scene_pass()),
                   output(quad("T/Copy", (0, "mrt", 1))),
                   textures=[tex("mrt", "PF_FLOAT32_RGBA", "PF_FLOAT16_RGBA")])
    g = build(catalog(c), ["G"])
    assert not surface(g, "G:mrt.0").needed
    assert "MRT surface 0: no pass samples it" in surface(g, "G:mrt.0").reason
    assert surface(g, "G:mrt.1").needed
    scene = next(p for p in g.passes if p.type == "render_scene")
    assert scene.mrt_mask == 0b10
    # surface 1 (8 bytes) + depth (4 bytes)
    assert g.allocated_bytes() == 64 * 32 * (8 + 4)


def test_depth_only_read_keeps_only_what_it_needs():
    c = compositor("G", target("mrt", clear(), scene_pass()),
                   output(quad("T/Copy", (0, "mrt", 0))),
                   textures=[tex("mrt", "PF_FLOAT32_RGBA", "PF_FLOAT32_RGBA")])
    g = build(catalog(c), ["G"])
    scene = next(p for p in g.passes if p.type == "render_scene")
    assert scene.mrt_mask == 0b01


def test_pass_overwritten_before_read_is_culled():
    c = compositor("A", target("rt", quad("T/Fill")), target("rt", quad("T/Gradient")),
                   output(quad("T/Copy", (0, "rt"))), textures=[tex("rt")])
    g = build(catalog(c), ["A"])
    assert names(g, live=False) == ["A:rt#0:render_quad"]


def test_blending_pass_keeps_what_it_blends_onto():
    from compositor.defs.model import BlendDef
    from graph_defs import material
    blend = material("T/AddBlend", "T/Fill_fp", blend=BlendDef("one", "one"))
    c = compositor("A", target("rt", quad("T/Fill")), target("rt", quad("T/AddBlend")),
                   output(quad("T/Copy", (0, "rt"))), textures=[tex("rt")])
    g = build(catalog(c, blend), ["A"])
    assert not g.culled_passes


def test_depth_tested_quad_keeps_what_its_depth_test_rejects():
    # A mask pass writes colour and depth; a quad testing against that depth
    # draws only where the test passes, so the mask's colour must survive.
    from graph_defs import material
    masked = material("T/Masked", "T/Fill_fp", depth_check=True)
    c = compositor("A", target("rt", quad("T/Fill")), target("rt", quad("T/Masked")),
                   output(quad("T/Copy", (0, "rt"))),
                   textures=[tex("rt", depth="PF_DEPTH16")])
    g = build(catalog(c, masked), ["A"])
    assert not g.culled_passes
    # the same quad without the depth test replaces every texel
    unmasked = material("T/Masked", "T/Fill_fp", depth_check=False)
    g = build(catalog(c, unmasked), ["A"])
    assert names(g, live=False) == ["A:rt#0:render_quad"]


def test_read_before_write_makes_texture_persistent():
    # Motion-blur style: 'sum' is read (last frame's) before it is rewritten.
    c = compositor("M", target("tmp", quad("T/Add", (0, "scene"), (1, "sum"))),
                   target("sum", quad("T/Copy", (0, "tmp"))),
                   target("scene", quad("T/Gradient")),
                   output(quad("T/Copy", (0, "sum"))),
                   textures=[tex("scene"), tex("sum"), tex("tmp")])
    g = build(catalog(c), ["M"])
    s = surface(g, "M:sum")
    assert s.persistent and "previous frame" in s.persistent_reason
    assert len({seg.slot for seg in s.segments}) == 1
    assert s.segments[0].slot in g.persistent_slots


def test_only_initial_target_is_persistent():
    c = compositor("A", target("rt", quad("T/Gradient"), only_initial=True),
                   output(quad("T/Copy", (0, "rt"))), textures=[tex("rt")])
    g = build(catalog(c), ["A"])
    assert g.passes[0].only_initial
    assert surface(g, "A:rt").persistent


# -- lifetimes and sharing ------------------------------------------------

def test_textures_with_disjoint_lifetimes_share_one_texture():
    # a -> b -> c -> d -> output: each only lives between two passes.
    c = compositor("A",
                   target("a", quad("T/Gradient")),
                   target("b", quad("T/Copy", (0, "a"))),
                   target("c", quad("T/Copy", (0, "b"))),
                   target("d", quad("T/Copy", (0, "c"))),
                   output(quad("T/Copy", (0, "d"))),
                   textures=[tex(n) for n in "abcd"])
    g = build(catalog(c), ["A"])
    slots = [surface(g, f"A:{n}").segments[0].slot for n in "abcd"]
    assert len(g.slots) == 2
    assert slots[0] == slots[2] and slots[1] == slots[3] and slots[0] != slots[1]
    assert g.allocated_bytes() == 2 * 64 * 32 * 16 < g.declared_bytes()


def test_different_descriptions_never_share():
    c = compositor("A",
                   target("a", quad("T/Gradient")),
                   target("b", quad("T/Copy", (0, "a"))),
                   target("c", quad("T/Copy", (0, "b"))),
                   output(quad("T/Copy", (0, "c"))),
                   textures=[tex("a"), tex("b"), tex("c", "PF_BYTE_RGBA")])
    g = build(catalog(c), ["A"])
    assert len(g.slots) == 3


def test_ping_pong_on_one_target_gets_two_textures():
    # UnsharpMask style: the second pass reads 'blurred' and writes it again.
    c = compositor("U", target("blurred", quad("T/BlurX", (0, "src"))),
                   target("blurred", quad("T/BlurX", (0, "blurred"))),
                   target("src", quad("T/Gradient")),
                   output(quad("T/Copy", (0, "blurred"))),
                   textures=[tex("blurred"), tex("src")])
    cat = catalog(c)
    # reorder: src must be rendered first
    c.techniques[0].targets.insert(0, c.techniques[0].targets.pop(2))
    g = build(cat, ["U"])
    s = surface(g, "U:blurred")
    assert len(s.segments) == 2
    assert s.segments[0].slot != s.segments[1].slot
    second = g.passes[2]
    assert second.reads[0].segment.slot != second.writes[0].segment.slot


def test_half_resolution_textures():
    c = compositor("A", target("half", quad("T/Gradient")),
                   output(quad("T/Copy", (0, "half"))), textures=[tex("half", scale=0.5)])
    g = build(catalog(c), ["A"], size=(65, 33))
    assert surface(g, "A:half").desc.width == 32 and surface(g, "A:half").desc.height == 16


def test_keep_makes_a_texture_readable():
    c = compositor("A", target("a", quad("T/Gradient")), target("b", quad("T/Copy", (0, "a"))),
                   target("c", quad("T/Copy", (0, "b"))), output(quad("T/Copy", (0, "c"))),
                   textures=[tex(n) for n in "abc"])
    g = build(catalog(c), ["A"])
    assert not surface(g, "A:a").segments[-1].intact_at_end    # reused by 'c'
    g = build(catalog(c), ["A"], keep=["a"])
    assert surface(g, "A:a").persistent and surface(g, "A:a").segments[-1].intact_at_end


# -- descriptions ------------------------------------------------------------

def test_describe_and_dot_mark_culled_passes():
    c = compositor("A", target("unused", quad("T/Fill")), output(quad("T/Gradient")),
                   textures=[tex("unused")])
    g = build(catalog(c), ["A"])
    d = describe(g)
    assert d["memory"]["allocated_bytes"] == 0
    assert d["memory"]["declared_bytes"] == 64 * 32 * 16
    unused = next(p for p in d["passes"] if p["name"] == "A:unused#0:render_quad")
    assert unused["culled"] and "nothing reads" in unused["reason"]
    tex_d = next(t for t in d["textures"] if t["name"] == "A:unused")
    assert tex_d["allocated"] is False and tex_d["reason"]
    dot = to_dot(g)
    assert dot.startswith("digraph") and "culled: nothing reads" in dot and "dashed" in dot
    import json
    json.dumps(d)       # JSON-able


def test_warnings_name_feedback_loops():
    from compositor.defs.model import BlendDef
    from graph_defs import material
    m = material("T/BlendCopy", "T/Copy_fp", __import__("graph_defs").unit(),
                 blend=BlendDef("one", "one"))
    c = compositor("A", target("rt", quad("T/Gradient")), target("rt", quad("T/BlendCopy",
                                                                             (0, "rt"))),
                   output(quad("T/Copy", (0, "rt"))), textures=[tex("rt")])
    g = build(catalog(c, m), ["A"])
    assert any("feedback loop" in str(w) for w in g.warnings)


def test_scene_pass_scheme_and_fallback():
    c = compositor("G", target("mrt", clear(), scene_pass(), scheme="GBuffer"),
                   output(quad("T/Copy", (0, "mrt", 0))),
                   textures=[tex("mrt", "PF_FLOAT32_RGBA", "PF_FLOAT32_RGBA")])
    cat = catalog(c)
    cat.scheme_materials["GBuffer"] = "T/GBuffer"
    g = build(cat, ["G"])
    scene = next(p for p in g.passes if p.type == "render_scene")
    assert scene.payload.scheme == "GBuffer" and scene.payload.scheme_fallback == "T/GBuffer"


def test_scheme_fallback_by_name_convention():
    cat = catalog()
    from graph_defs import material
    cat.materials["SSAO/GBuffer"] = material("SSAO/GBuffer", "T/GBuf_fp", vp="T/GBuf_vp",
                                             scheme="GBuffer")
    # Two materials named */GBuffer: ambiguous, so no guess.
    assert cat.scheme_fallback("GBuffer") is None
    del cat.materials["T/GBuffer"]
    assert cat.scheme_fallback("GBuffer") == "SSAO/GBuffer"
    assert cat.scheme_fallback("Default") is None and cat.scheme_fallback("Other") is None
    cat.scheme_materials["Other"] = "T/Copy"
    assert cat.scheme_fallback("Other") == "T/Copy"


def test_loc_strings_in_describe():
    c = compositor("A", output(quad("T/Gradient")))
    d = describe(build(catalog(c), ["A"]))
    assert d["passes"][0]["loc"].startswith("test.compositor:")
    assert isinstance(SourceLoc("x", 1, 1), SourceLoc)

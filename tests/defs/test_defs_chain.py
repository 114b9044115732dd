"""Chains: our object class (see compositor.defs.chain)."""
from __future__ import annotations

from compositor.library.load import load_group

COMPOSITORS = "".join(f"compositor {n} {{ technique {{ target_output {{ }} }} }}\n"
                      for n in ("G", "AO", "Blur", "Mod"))


def test_chain_entries_and_states(compile_script):
    lib = compile_script(COMPOSITORS + """
chain SSAO/Chain
{
    compositor G
    compositor AO on
    compositor Blur
    compositor Mod off      // present but disabled
}
""", "c.compositor")
    assert lib.diagnostics == []
    ch = lib.chains["SSAO/Chain"]
    assert [(e.compositor, e.enabled) for e in ch.entries] == \
        [("G", True), ("AO", True), ("Blur", True), ("Mod", False)]
    assert ch.enabled == ["G", "AO", "Blur"] and ch.origin == "c.compositor"
    assert (ch.entries[3].loc.line, ch.entries[3].loc.column) == (11, 16)


def test_inheritance_appends_and_toggles_in_place(compile_script):
    lib = compile_script(COMPOSITORS + """
abstract chain Base { compositor G
 compositor AO
 compositor Mod off }
chain Derived : Base
{
    compositor Mod on
    compositor Blur
    compositor AO off
}
""", "c.compositor")
    assert lib.diagnostics == [] and set(lib.chains) == {"Derived"}
    assert [(e.compositor, e.enabled) for e in lib.chains["Derived"].entries] == \
        [("G", True), ("AO", False), ("Mod", True), ("Blur", True)]


def test_chain_errors(compile_script, messages):
    lib = compile_script(COMPOSITORS + """
chain A { compositor Nope
 compositor G maybe
 compositors G
 pass { } }
chain { }
chain Empty { }
""", "c.compositor")
    assert messages(lib) == [
        "chain 'A': compositor 'Nope' is not defined in resource group 'General'",
        "'compositor' expects on|off, got 'maybe'",
        "unknown keyword 'compositors' in chain; did you mean 'compositor'?",
        "unexpected object 'pass' in chain 'A'; a chain lists 'compositor NAME [on|off]' lines",
        "chain needs a name: 'chain NAME { compositor A  compositor B }'",
    ]
    assert messages(lib, "warning") == ["chain 'Empty' has no compositors"]


def test_chain_files_load_last_and_see_every_compositor(make_group):
    group = make_group({"a.chain": "chain K { compositor G }\n", "z.compositor": COMPOSITORS})
    lib = load_group(group)
    assert lib.errors == [] and lib.files[-1].endswith("a.chain")
    assert lib.chains["K"].enabled == ["G"]


def test_a_template_makes_one_chain_per_combination(compile_script):
    lib = compile_script(COMPOSITORS.replace("AO", "AO/One") + COMPOSITORS.replace(
        "compositor G ", "compositor AO/Two ").replace("compositor Blur ", "compositor Sharp ")
        .replace("compositor Mod ", "compositor X ").replace("compositor AO ", "compositor Y ")
        + """
chain S/<ao>/<post>
{
    compositor G
    compositor AO/<ao>
    compositor <post>
    compositor Mod off
    each ao One Two
    each post Blur Sharp
}
""", "c.compositor")
    assert lib.diagnostics == []
    # the first 'each' varies slowest
    assert list(lib.chains) == ["S/One/Blur", "S/One/Sharp", "S/Two/Blur", "S/Two/Sharp"]
    ch = lib.chains["S/Two/Sharp"]
    assert [(e.compositor, e.enabled) for e in ch.entries] == \
        [("G", True), ("AO/Two", True), ("Sharp", True), ("Mod", False)]
    # every chain is located at the template, each entry at its line
    assert (ch.loc.line, ch.loc.column) == (10, 7) and ch.entries[1].loc.line == 13


def test_a_template_inherits_its_entries_and_lists(compile_script):
    lib = compile_script(COMPOSITORS + """
abstract chain Base { compositor G
 each post Blur Mod }
chain T/<post> : Base { compositor <post> }
""", "c.compositor")
    assert lib.diagnostics == []
    assert {n: c.enabled for n, c in lib.chains.items()} == \
        {"T/Blur": ["G", "Blur"], "T/Mod": ["G", "Mod"]}


def test_template_errors_are_located(compile_script, messages):
    lib = compile_script(COMPOSITORS + """
chain A/<x> { compositor <y>
 each x G AO }
chain B { compositor G
 each x G }
chain C/<x { compositor G }
chain D/<x> { each x G G
 compositor G }
chain E/<x> { each x
 compositor G }
chain F/<x> { each x G
 each x AO
 compositor <x> }
""", "c.compositor")
    errors = [d for d in lib.diagnostics if d.severity == "error"]
    assert messages(lib) == [
        "placeholder '<y>' in compositor '<y>' has no 'each' line",
        "placeholder '<x>' is not in the chain's name 'B': every combination would make "
        "a chain of that one name",
        "unbalanced '<' or '>' in chain name 'C/<x'; a placeholder is written <NAME>",
        "'G' is listed twice in 'each x'",
        "'each' expects at least 2 arguments (PLACEHOLDER VALUE...), got 1",
        "placeholder '<x>' already has an 'each' line at line 15",
    ]
    # file:line:column of what is wrong: the placeholder itself, inside its word
    at = [(d.loc.line, d.loc.column) for d in errors]
    assert at[:3] == [(6, 26), (9, 7), (10, 9)]
    # a broken template makes no chain, and the rest of the script still loads
    assert lib.chains == {} and set(lib.compositors) == {"G", "AO", "Blur", "Mod"}


def test_a_template_is_bounded(compile_script, messages):
    import compositor.defs.chain as chain_defs

    values = " ".join(f"v{i}" for i in range(101))
    lib = compile_script(f"chain T/<a>/<b> {{ each a {values}\n each b {values}\n"
                         f" compositor G }}\n", "c.compositor")
    assert chain_defs.MAX_TEMPLATE_CHAINS < 101 * 101
    assert messages(lib) == ["chain template 'T/<a>/<b>' makes 10,201 chains, more than 10,000"]
    assert lib.chains == {}


def test_the_ssao_chains_come_from_templates():
    """SSAO.chain: one template for every technique x filter, one for the
    G-buffer's views, and the limit written out."""
    from compositor.resource_groups import ResourceConfig, default_resources_cfg
    from compositor.library.load import load_config

    lib = load_config(ResourceConfig.parse(default_resources_cfg()), cache=False)["General"]
    ssao = {n: c for n, c in lib.chains.items() if c.origin.endswith("SSAO.chain")}
    techniques = {n.split("/")[1] for n in ssao if n.count("/") == 2 and "GBuffer" not in n}
    filters = {n.split("/")[2] for n in ssao if n.count("/") == 2 and "GBuffer" not in n}
    assert len(techniques) == 9 and len(filters) == 8
    for t in techniques:
        for f in filters:
            assert ssao[f"SSAO/{t}/{f}"].enabled == ["SSAO/GBuffer", f"SSAO/{t}",
                                                     f"SSAO/Post/{f}"]
            assert ssao[f"SSAO/{t}/{f}"].entries[-1].compositor == "SSAO/Post/Modulate"
    assert len(ssao) == 9 * 8 + 3 + 1


def test_a_template_error_in_an_imported_base_is_located_in_its_file(make_group):
    group = make_group({"z.compositor": COMPOSITORS,
                        "base.chain": "abstract chain Base\n{\n    compositor <ao>\n}\n",
                        "t.chain": "import Base from base.chain\n"
                                   "chain T/<post> : Base { compositor <post>\n each post G }\n"})
    lib = load_group(group)
    (err,) = lib.errors
    assert err.message.startswith("placeholder '<ao>' in compositor '<ao>' has no 'each' line")
    assert err.loc.file.endswith("base.chain") and (err.loc.line, err.loc.column) == (3, 16)
    assert lib.chains == {}

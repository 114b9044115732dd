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

"""Chains: our object class for an ordered list of compositors.

OGRE 1.x builds compositor chains in C++ only (``CompositorManager::
addCompositor``). Here a chain can be written in any script file (a
``.compositor`` typically) or in a ``.chain`` file, which loads after every
other script of its resource group::

    chain SSAO/HemisphereMC/CrossBilateral
    {
        compositor SSAO/GBuffer
        compositor SSAO/HemisphereMC
        compositor SSAO/Post/CrossBilateralFilter
        compositor SSAO/Post/Modulate off      // present but disabled
    }

Semantics:

- ``compositor NAME [on|off]`` appends compositor NAME, enabled unless
  ``off`` (``on`` is the default, like ``CompositorManager::setCompositorEnabled``).
- A chain holds each compositor once. A line naming a compositor the chain
  already has (typically one inherited from a base) does not add it again:
  it sets that entry's state in place. This is how a derived chain turns a
  base's entry on or off without repeating the list.
- Chains inherit like every object: ``chain B : A { compositor X }`` is A's
  entries, then X; ``abstract chain`` declares one that is only a base.
- The compositors must exist in the chain's resource group; the loader
  checks that once the whole group is compiled (:mod:`compositor.library.link`).
- As in OGRE, ``input previous`` of the first enabled compositor is the
  scene, and only the last enabled compositor's ``target_output`` reaches
  the viewport (the render graph's rules).
"""
from __future__ import annotations

from compositor.defs.keywords import Ctx, Keyword, KeywordTable, choice
from compositor.defs.model import ChainDef, ChainEntryDef
from compositor.script.nodes import Obj, Prop


def _entry(chain: ChainDef, p: Prop, c: Ctx) -> None:
    name = p.values[0].value
    enabled = True
    if len(p.values) > 1:
        enabled = choice(p, 1, {"on": True, "off": False, "true": True, "false": False,
                                "yes": True, "no": False}, "on|off")
    for k, e in enumerate(chain.entries):
        if e.compositor == name:
            chain.entries[k] = ChainEntryDef(name, enabled, e.loc)
            return
    chain.entries.append(ChainEntryDef(name, enabled, loc=p.loc(p.values[0])))


CHAIN = KeywordTable("chain", {
    "compositor": Keyword(_entry, 1, 2, "NAME [on|off]"),
})


def translate_chain(obj: Obj, ctx: Ctx) -> ChainDef | None:
    if not obj.name:
        ctx.error(obj, "chain needs a name: 'chain NAME { compositor A  compositor B }'")
        return None
    if obj.values:
        ctx.error(obj, f"chain '{obj.name}' takes only a name (and ': BASE'); unexpected "
                       f"'{obj.values[0].value}'", obj.values[0])
    chain = ChainDef(obj.name, group=ctx.group, origin=ctx.origin, loc=obj.loc(obj.name_tok))
    for c in obj.children:
        if isinstance(c, Prop):
            CHAIN.apply(chain, c, ctx)
        else:
            ctx.error(c, f"unexpected object '{c.cls}' in chain '{obj.name}'; a chain lists "
                         f"'compositor NAME [on|off]' lines")
    if not chain.entries:
        ctx.warning(obj, f"chain '{obj.name}' has no compositors", obj.name_tok)
    return chain


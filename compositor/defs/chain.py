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

Chain templates: one object for every combination of a few lists, as the
SSAO sample chains every technique with every filter::

    chain SSAO/<technique>/<filter>
    {
        compositor SSAO/GBuffer
        compositor SSAO/<technique>
        compositor SSAO/Post/<filter>
        each technique Crytek HemisphereMC Volumetric
        each filter NoFilter BoxFilter
    }

- ``each NAME VALUE...`` gives placeholder ``<NAME>`` its values; the
  object makes one chain per combination (the first ``each`` varies
  slowest), with every ``<NAME>`` in its name and its compositor lines
  replaced by the combination's value: six chains here, from
  ``SSAO/Crytek/NoFilter`` to ``SSAO/Volumetric/BoxFilter``.
- Every placeholder of ``each`` must be in the chain's name (else two
  chains would get one name), and every ``<NAME>`` used must have an
  ``each`` line; a template makes at most :data:`MAX_TEMPLATE_CHAINS` chains.
- Inheritance applies first, so a template may derive from an abstract
  chain (its entries come first) and a base may hold ``each`` lines.
"""
from __future__ import annotations

import itertools
import re

from lark import Token

from compositor.defs.keywords import BadValue, Ctx, Keyword, KeywordTable, choice
from compositor.defs.model import ChainDef, ChainEntryDef
from compositor.errors import SourceLoc
from compositor.script.nodes import Obj, Prop, Source
from compositor.script.report import did_you_mean

#: Chains one template may make (a product of long lists grows fast; the
#: SSAO sample's largest makes 45).
MAX_TEMPLATE_CHAINS = 10_000

_PLACEHOLDER = re.compile(r"<([^<>]*)>")
_STATES = {"on": True, "off": False, "true": True, "false": False, "yes": True, "no": False}


class _Lines:
    """A chain object's lines, before any placeholder is replaced."""

    def __init__(self) -> None:
        self.entries: list[tuple[Prop, bool]] = []
        self.each: dict[str, tuple[Prop, list[str]]] = {}
        #: Placeholders whose 'each' line was wrong (already reported).
        self.failed: set[str] = set()


def _entry(lines: _Lines, p: Prop, c: Ctx) -> None:
    enabled = True
    if len(p.values) > 1:
        enabled = choice(p, 1, _STATES, "on|off")
    lines.entries.append((p, enabled))


def _each(lines: _Lines, p: Prop, c: Ctx) -> None:
    name_tok = p.values[0]
    name = name_tok.value
    if not re.fullmatch(r"\w+", name):
        raise BadValue(name_tok, f"'each' expects a placeholder name (letters, digits, _), "
                                 f"got '{name}'", ("'each technique Crytek HemisphereMC' "
                                                   "fills <technique>",))
    if name in lines.each:
        raise BadValue(name_tok, f"placeholder '<{name}>' already has an 'each' line at "
                                 f"line {lines.each[name][0].key.line}")
    values: list[str] = []
    for v in p.values[1:]:
        if "<" in v.value or ">" in v.value:
            raise BadValue(v, f"a value of 'each {name}' may not contain '<' or '>'")
        if v.value in values:
            raise BadValue(v, f"'{v.value}' is listed twice in 'each {name}'")
        values.append(v.value)
    lines.each[name] = (p, values)


CHAIN = KeywordTable("chain", {
    "compositor": Keyword(_entry, 1, 2, "NAME [on|off]"),
    "each": Keyword(_each, 2, None, "PLACEHOLDER VALUE..."),
})


def _at(src: Source, tok: Token, offset: int) -> SourceLoc:
    """Where character ``offset`` of word ``tok`` is."""
    if tok.line is None or tok.column is None:
        return src.loc_of(tok)
    return src.loc(tok.line, tok.column + offset)


def _placeholders(tok: Token, src: Source, ctx: Ctx, what: str) -> list[str] | None:
    """The placeholder names in ``tok`` (a word of ``src``), or None
    (reported) when it has a stray '<' or '>' or a bad name."""
    text = tok.value
    names = [m.group(1) for m in _PLACEHOLDER.finditer(text)]
    rest = _PLACEHOLDER.sub("", text)
    if "<" in rest or ">" in rest:
        at = text.index("<" if "<" in rest else ">")
        ctx.rep.error(_at(src, tok, at),
                      f"unbalanced '<' or '>' in {what} '{text}'; a placeholder is written "
                      f"<NAME>")
        return None
    for n in names:
        if not re.fullmatch(r"\w+", n):
            ctx.rep.error(_at(src, tok, text.index(f"<{n}>")),
                          f"'<{n}>' in {what} '{text}' is not a placeholder name (letters, "
                          f"digits, _)")
            return None
    return names


def _undeclared(tok: Token, names: list[str], lines: _Lines, chain: str, src: Source,
                ctx: Ctx, what: str) -> bool:
    """Whether a placeholder of ``tok`` has no (valid) 'each' line; the first
    one is reported unless its 'each' line was (a wrong one)."""
    missing = [n for n in names if n not in lines.each]
    unreported = [n for n in missing if n not in lines.failed]
    if unreported:
        n = unreported[0]
        ctx.rep.error(_at(src, tok, tok.value.index(f"<{n}>")),
                      f"placeholder '<{n}>' in {what} '{tok.value}' has no 'each' line"
                      + did_you_mean(n, list(lines.each)),
                      (f"give its values with 'each {n} VALUE...' in chain '{chain}'",))
    return bool(missing)


def translate_chain(obj: Obj, ctx: Ctx) -> ChainDef | list[ChainDef] | None:
    """One chain, or the chains of a template (a list); None when broken."""
    name_tok = obj.name_tok
    if not obj.name or name_tok is None:
        ctx.error(obj, "chain needs a name: 'chain NAME { compositor A  compositor B }'")
        return None
    if obj.values:
        ctx.error(obj, f"chain '{obj.name}' takes only a name (and ': BASE'); unexpected "
                       f"'{obj.values[0].value}'", obj.values[0])
    lines = _Lines()
    for c in obj.children:
        if isinstance(c, Prop):
            if not CHAIN.apply(lines, c, ctx) and c.key.value == "each" and c.values:
                lines.failed.add(c.values[0].value)
        else:
            ctx.error(c, f"unexpected object '{c.cls}' in chain '{obj.name}'; a chain lists "
                         f"'compositor NAME [on|off]' lines")
    in_name = _placeholders(name_tok, obj.src, ctx, "chain name")
    if in_name is None:
        return None
    # a template with a wrong 'each' line makes no chain rather than some
    broken = _undeclared(name_tok, in_name, lines, obj.name, obj.src, ctx, "chain name") \
        or bool(lines.failed)
    for name, (p, _) in lines.each.items():
        if name not in in_name:
            ctx.error(p, f"placeholder '<{name}>' is not in the chain's name '{obj.name}': "
                         f"every combination would make a chain of that one name",
                      p.values[0], (f"name the chain like '{obj.name}/<{name}>'",))
            broken = True
    entries: list[tuple[Prop, bool]] = []
    for p, enabled in lines.entries:
        # an entry may come from a base in another file: located in its own
        names = _placeholders(p.values[0], p.src, ctx, "compositor")
        if names is None or _undeclared(p.values[0], names, lines, obj.name, p.src, ctx,
                                        "compositor"):
            broken = True
            continue
        entries.append((p, enabled))
    if broken:
        return None
    if not lines.each:
        chain = _make(obj, {}, entries, ctx)
        if not chain.entries:
            ctx.warning(obj, f"chain '{obj.name}' has no compositors", obj.name_tok)
        return chain
    keys = list(lines.each)
    total = 1
    for k in keys:
        total *= len(lines.each[k][1])
    if total > MAX_TEMPLATE_CHAINS:
        ctx.error(obj, f"chain template '{obj.name}' makes {total:,} chains, more than "
                       f"{MAX_TEMPLATE_CHAINS:,}", obj.name_tok)
        return None
    if not entries:
        ctx.warning(obj, f"chain template '{obj.name}' has no compositors", obj.name_tok)
    return [_make(obj, dict(zip(keys, combo)), entries, ctx)
            for combo in itertools.product(*(lines.each[k][1] for k in keys))]


def _fill(text: str, values: dict[str, str]) -> str:
    return _PLACEHOLDER.sub(lambda m: values[m.group(1)], text) if values else text


def _make(obj: Obj, values: dict[str, str], entries: list[tuple[Prop, bool]],
          ctx: Ctx) -> ChainDef:
    chain = ChainDef(_fill(obj.name, values), group=ctx.group, origin=ctx.origin,
                     loc=obj.loc(obj.name_tok))
    for p, enabled in entries:
        name = _fill(p.values[0].value, values)
        for k, e in enumerate(chain.entries):
            if e.compositor == name:
                chain.entries[k] = ChainEntryDef(name, enabled, e.loc)
                break
        else:
            chain.entries.append(ChainEntryDef(name, enabled, loc=p.loc(p.values[0])))
    return chain

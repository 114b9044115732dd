"""The script language: text -> syntax tree, nothing of what the objects mean.

``grammar.lark`` (the syntax, LALR) and :mod:`.parser` (tokens to syntax
nodes, with error recovery) -> :mod:`.compiler` (imports, inheritance,
``abstract``, variables, on the tree; imports are resolved by a callback the
caller gives) -> the compiled tree of top-level objects. :mod:`.nodes` is the
tree, :mod:`.report` collects located errors. What the objects mean (their
definitions) is :mod:`compositor.defs`; loading a group, translating, linking
and caching is :mod:`compositor.library`.
"""

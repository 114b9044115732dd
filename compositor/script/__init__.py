"""The script compiler: OGRE's generic script syntax to definitions.

``grammar.lark`` (the syntax, LALR) and :mod:`.parser` (tokens to syntax
nodes, with error recovery) -> :mod:`.compiler` (imports, inheritance,
``abstract``, variables) -> the translators of :mod:`compositor.defs` ->
:mod:`.link` (a group's duplicates and cross-references) -> a
:class:`~compositor.library.Library`. :mod:`.load` is the entry point
(:func:`~compositor.script.load.load_group`,
:func:`~compositor.script.load.load_config`,
:func:`~compositor.script.load.compile_text`); :mod:`.cache` keeps compiled
scripts on disk, keyed by content.
"""

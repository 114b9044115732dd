"""What the browser can show: every chain and compositor of the resource groups.

Any of them is a chain the browser builds (a compositor alone is a chain of
one, as ``compositor render --chain NAME`` takes it). Declared ``chain``
objects come first, then compositors, each sorted by name; the SSAO sample's
technique and filter pickers (:mod:`compositor.ssao.choices`) are one use of
the browser on top of this list, not the only one.
"""
from __future__ import annotations

from compositor.frontend.catalog import Catalog


def browsable_chains(catalog: Catalog) -> list[str]:
    """Names the chain picker lists: declared chains, then compositors."""
    chains = sorted(catalog.chains)
    return chains + sorted(n for n in catalog.compositors if n not in catalog.chains)

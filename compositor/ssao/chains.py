"""The SSAO chains a command runs: technique x filter grids and their names.

The sample's techniques, filters and their chains come from the viewer's
sample description (:mod:`compositor.ssao.choices`, read only), which finds
them in the compiled scripts: a user's own ``SSAO/<Name>`` compositor can be
benchmarked and shown on a sheet like the sample's own.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Sequence

from compositor.errors import UsageError
from compositor.frontend.catalog import Catalog
from compositor.frontend.chain import ChainSpec


@dataclass(frozen=True)
class Cell:
    """One technique x filter of a grid, with its chain."""

    technique: str
    filter: str
    chain: ChainSpec

    @property
    def label(self) -> str:
        return f"{self.technique}/{self.filter}"


def _choices(catalog: Catalog):
    from compositor.ssao.choices import SampleChoices

    choices = SampleChoices.from_catalog(catalog)
    if not choices.usable:
        raise UsageError("the resource group holds no SSAO sample (SSAO/GBuffer, an "
                         "SSAO/<Technique> and an SSAO/Post/<Filter> compositor)")
    return choices


def _pick(given: str | None, known: Sequence[str], what: str,
          variants: Sequence[str] = ()) -> list[str]:
    """The names of ``given``, each one of ``known`` or ``variants``; all of
    ``known`` (the variants only when named) when nothing is given."""
    if not given:
        return list(known)
    names = [n.strip() for n in given.split(",") if n.strip()]
    unknown = [n for n in names if n not in known and n not in variants]
    if unknown:
        raise UsageError(f"unknown {what} {', '.join(unknown)}; known: "
                         f"{', '.join([*known, *variants])}")
    if not names:
        raise UsageError(f"--{what}s names no {what}")
    return names


def grid(catalog: Catalog, techniques: str | None = None, filters: str | None = None,
         modulate: bool = False, pictures: bool = False) -> list[Cell]:
    """Every technique x filter cell (subsets: comma-separated names), in the
    sample's order, each with its chain (the declared one when the scripts
    have it). ``pictures``: by default only filters whose pictures differ
    (``SampleChoices.picture_filters``)."""
    from compositor.ssao.choices import sample_chain

    choices = _choices(catalog)
    ts = _pick(techniques, choices.techniques, "technique", choices.variants)
    fs = _pick(filters, choices.filters, "filter")
    if pictures and not filters:
        fs = choices.picture_filters
    if modulate and not choices.has_modulate:
        raise UsageError("--modulate: the scripts have no SSAO/Post/Modulate")
    return [Cell(t, f, sample_chain(catalog, t, f, modulate)) for t in ts for f in fs]


def parameter_values(sets: Sequence[tuple[str, Any]]) -> dict[str, float]:
    """``--set`` values by uniform name (a ``material:`` prefix dropped), for
    the fetch declarations; vectors keep their first component."""
    out: dict[str, float] = {}
    for name, value in sets:
        uniform = name.rpartition(":")[2]
        v = value[0] if isinstance(value, (tuple, list)) else value
        out[uniform] = float(v)
    return out


def parameters_of(res, cells: Sequence[Cell]) -> list[set[str]]:
    """The names ``set_param`` accepts in each cell's graph (compiled once at
    16x16: the programs are cached for the real sizes)."""
    out = []
    for cell in cells:
        with res.compile(cell.chain, (16, 16), timing="off") as g:
            out.append(set(g.params))
    return out


def check_sets(res, cells: Sequence[Cell], sets: Sequence[tuple[str, Any]]) -> list[set[str]]:
    """Fail early, with the names known, on a ``--set`` no chain has; return
    each cell's parameter names (a --set applies to the chains that have it)."""
    names = parameters_of(res, cells) if sets else [set() for _ in cells]
    known = set().union(*names) if names else set()
    unknown = [n for n, _ in sets if n not in known]
    if unknown:
        from compositor.graph.lookup import suggest

        raise UsageError(f"unknown parameter '{unknown[0]}'{suggest(unknown[0], known)}; the "
                         f"chains' materials set: {', '.join(sorted(known)) or 'none'}")
    return names


def apply_sets(graph, sets: Sequence[tuple[str, Any]], names: set[str]) -> None:
    """Set the ``--set`` values the graph has (``names``: its parameters)."""
    for name, value in sets:
        if name in names:
            graph.set_param(name, value)

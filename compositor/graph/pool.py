"""A pool of physical textures keyed by description, shared across rebuilds.

A graph leases one texture per slot (:attr:`RenderGraph.slots`) when it is
made ready and gives them back when released; the next graph with the same
descriptions gets the same textures back instead of new ones, so rebuilding
(hot reload, a changed parameter) allocates nothing. Textures nobody has
leased for ``keep_generations`` leases are destroyed (a resize does not
keep the old size's textures forever).

The pool does not know GL: it calls ``create(desc)`` and ``destroy(handle)``.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Callable, Generic, Hashable, Sequence, TypeVar

from compositor.graph.model import TextureDesc

T = TypeVar("T")


@dataclass
class _Entry(Generic[T]):
    desc: TextureDesc
    handle: T
    last_used: int = 0
    owner: Hashable | None = None


class TexturePool(Generic[T]):
    def __init__(self, create: Callable[[TextureDesc], T], destroy: Callable[[T], None],
                 keep_generations: int = 2) -> None:
        self._create = create
        self._destroy = destroy
        self.keep_generations = keep_generations
        self._entries: list[_Entry[T]] = []
        self._leases: dict[Hashable, list[_Entry[T]]] = {}
        self._loans: dict[Hashable, tuple[Hashable, list[_Entry[T]]]] = {}
        self.generation = 0
        self.created = 0
        self.destroyed = 0

    def acquire(self, owner: Hashable, descs: Sequence[TextureDesc],
                borrow_from: Hashable | None = None) -> list[T]:
        """One texture per description; ``owner`` must not hold a lease yet.

        With ``borrow_from`` (the graph being replaced by a rebuild, which is
        not running meanwhile) its textures are taken first: a rebuild then
        needs no new memory. Until :meth:`commit`, releasing ``owner`` (the
        rebuild failed) gives borrowed textures back to the lender, whose
        graph keeps running.
        """
        if owner in self._leases:
            raise ValueError(f"{owner!r} already holds textures from this pool")
        self.generation += 1
        got: list[_Entry[T]] = []
        loaned: list[_Entry[T]] = []
        lender = self._leases.get(borrow_from) if borrow_from is not None else None
        for desc in descs:
            entry = None
            if lender is not None:
                entry = next((e for e in lender if e.desc == desc and e not in loaned), None)
                if entry is not None:
                    loaned.append(entry)
            if entry is None:
                entry = next((e for e in self._entries if e.owner is None and e.desc == desc),
                             None)
            if entry is None:
                entry = _Entry(desc, self._create(desc))
                self.created += 1
                self._entries.append(entry)
            entry.owner = owner
            entry.last_used = self.generation
            got.append(entry)
        self._leases[owner] = got
        if loaned:
            self._loans[owner] = (borrow_from, loaned)
        self.trim()
        return [e.handle for e in got]

    def commit(self, owner: Hashable) -> None:
        """A rebuild succeeded: borrowed textures are ``owner``'s for good
        (the lender, released next, keeps only what was not borrowed)."""
        loan = self._loans.pop(owner, None)
        if loan is not None:
            lender, loaned = loan
            if lender in self._leases:
                self._leases[lender] = [e for e in self._leases[lender] if e not in loaned]

    def release(self, owner: Hashable) -> None:
        loan = self._loans.pop(owner, None)
        back = set(map(id, loan[1])) if loan is not None and loan[0] in self._leases else set()
        for e in self._leases.pop(owner, []):
            if id(e) in back:
                e.owner = loan[0]
                continue
            if e.owner is owner:
                e.owner = None
                e.last_used = self.generation
        # A lender released while its textures are on loan: they are the borrower's.
        for borrower, (lender, loaned) in list(self._loans.items()):
            if lender == owner:
                for e in loaned:
                    e.owner = borrower
                del self._loans[borrower]

    def trim(self, everything: bool = False) -> int:
        """Destroy free textures idle for more than ``keep_generations`` leases
        (all free ones with ``everything``); returns how many."""
        keep: list[_Entry[T]] = []
        n = 0
        for e in self._entries:
            idle = self.generation - e.last_used
            if e.owner is None and (everything or idle > self.keep_generations):
                self._destroy(e.handle)
                self.destroyed += 1
                n += 1
            else:
                keep.append(e)
        self._entries = keep
        return n

    # -- figures -----------------------------------------------------------
    @property
    def live(self) -> int:
        return len(self._entries)

    @property
    def live_bytes(self) -> int:
        return sum(e.desc.nbytes for e in self._entries)

    @property
    def leased_bytes(self) -> int:
        return sum(e.desc.nbytes for e in self._entries if e.owner is not None)

    @property
    def free(self) -> int:
        return sum(1 for e in self._entries if e.owner is None)

    def owners(self) -> list[Hashable]:
        return list(self._leases)

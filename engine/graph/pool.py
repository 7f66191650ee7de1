"""The transient pool: physical resources keyed by their resolved descriptor, kept across frames.

Within a compile, a slot is handed to the next resource with an equal descriptor once the
previous holder's last pass is over (aliasing). Across compiles, a name gets its previous slot
back when the descriptor is unchanged, so a resize re-creates only what the resize changed.
The pool never touches a GPU: it calls allocator.create(desc) -> handle and
allocator.destroy(handle); the GPU executor passes an allocator that makes real textures.
"""
from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Protocol

from .resources import PhysicalBuffer, PhysicalTexture

__all__ = ["Allocator", "FakeAllocator", "Lifetime", "TransientPool"]


class Allocator(Protocol):
    def create(self, desc: PhysicalTexture | PhysicalBuffer) -> object: ...
    def destroy(self, handle: object) -> None: ...


class FakeAllocator:
    """Hands out integer handles and records every call: the CPU stand-in for tests and docs."""

    def __init__(self):
        self.created: list[tuple[int, PhysicalTexture | PhysicalBuffer]] = []
        self.destroyed: list[int] = []

    def create(self, desc) -> int:
        handle = len(self.created) + 1
        self.created.append((handle, desc))
        return handle

    def destroy(self, handle) -> None:
        self.destroyed.append(handle)

    @property
    def live(self) -> int:
        return len(self.created) - len(self.destroyed)


@dataclass(frozen=True)
class Lifetime:
    """One logical resource's need: this descriptor from plan index first to last, inclusive."""

    name: str
    desc: PhysicalTexture | PhysicalBuffer
    first: int
    last: int


@dataclass
class _Entry:
    serial: int
    desc: PhysicalTexture | PhysicalBuffer
    handle: object
    idle: int = 0  # compiles since last used

    @property
    def slot(self) -> str:
        return f"t{self.serial}"


class TransientPool:
    """Persist one per device (or window) and pass it to every compile.

    max_idle_compiles: how many compiles an unused entry survives before it is destroyed
    (0: at the end of the first compile that did not need it; raise it if a toggled pass
    should not make its textures churn).
    """

    def __init__(self, allocator: Allocator | None = None, *, max_idle_compiles: int = 0):
        self.allocator = allocator if allocator is not None else FakeAllocator()
        self.max_idle_compiles = max_idle_compiles
        self._entries: dict[str, _Entry] = {}
        self._last_slot: dict[str, str] = {}  # name -> slot it had in the last compile
        self._serial = 0

    def __len__(self) -> int:
        return len(self._entries)

    @property
    def slots(self) -> dict[str, PhysicalTexture | PhysicalBuffer]:
        return {slot: e.desc for slot, e in self._entries.items()}

    def handle(self, slot: str) -> object:
        return self._entries[slot].handle

    def allocate(self, lifetimes: Sequence[Lifetime]) -> dict[str, str]:
        """Assign a slot to every lifetime (name -> slot); then drop entries idle too long."""
        busy_until: dict[str, int] = {}  # slot -> last pass index of its holder this compile
        assigned: dict[str, str] = {}
        # Slots that names of this compile held last time: not handed to newcomers first.
        reserved = {self._last_slot[lt.name] for lt in lifetimes if lt.name in self._last_slot}
        for lt in sorted(lifetimes, key=lambda lt: lt.first):  # stable: ties keep input order
            slot = self._pick(lt, busy_until, reserved)
            busy_until[slot] = lt.last
            assigned[lt.name] = slot
        for slot, entry in list(self._entries.items()):
            entry.idle = 0 if slot in busy_until else entry.idle + 1
            if entry.idle > self.max_idle_compiles:
                self.allocator.destroy(entry.handle)
                del self._entries[slot]
        self._last_slot = dict(assigned)
        return assigned

    def release_all(self) -> None:
        """Destroy everything (device lost, shutdown); the next compile re-creates what it needs."""
        for entry in self._entries.values():
            self.allocator.destroy(entry.handle)
        self._entries.clear()
        self._last_slot.clear()

    def _pick(self, lt: Lifetime, busy_until: dict[str, int], reserved: set[str]) -> str:
        def free(slot: str) -> bool:
            entry = self._entries.get(slot)
            return (entry is not None and entry.desc == lt.desc
                    and busy_until.get(slot, -1) < lt.first)

        # 1. the slot this name had last compile: handles stay put from frame to frame
        previous = self._last_slot.get(lt.name)
        if previous is not None and free(previous):
            return previous
        by_age = sorted(self._entries.values(), key=lambda e: e.serial)
        # 2. alias a slot already used this compile whose holder is done: fewer textures
        for entry in by_age:
            if entry.slot in busy_until and free(entry.slot):
                return entry.slot
        # 3. an idle entry from an earlier compile, one nobody else will ask back first
        for entry in sorted(by_age, key=lambda e: e.slot in reserved):
            if free(entry.slot):
                return entry.slot
        # 4. a new one
        entry = _Entry(self._serial, lt.desc, self.allocator.create(lt.desc))
        self._serial += 1
        self._entries[entry.slot] = entry
        return entry.slot

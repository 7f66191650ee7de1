"""An animation controller in the manner of ID3DXAnimationController.

Tracks (slots) each play one animation set with a weight, a speed, a position (the track's own
time in seconds), an enable flag and a priority (low or high). ``advance_time(dt)`` moves the
global time and every enabled track by dt × speed; ``cross_fade(to_set, duration)`` ramps the
current track down and a free track with the new set up, linearly, then disables the old one.
``local_matrices()`` samples and blends the enabled tracks (see xframe.anim.blend).

One controller can drive C characters that share a skeleton and its sets (``instances=C``):
weight, speed, position and enable are then per character ((C,) arrays; scalars broadcast),
while a track's set and priority are shared. Everything per frame is then a few NumPy calls
on (C, N) arrays whatever C is, which is what makes a crowd cheap. With ``instances=None``
(one character) getters return scalars and ``local_matrices`` returns (N, 4, 4).

Time is injected: nothing here reads a clock.
"""

from __future__ import annotations

from dataclasses import dataclass
from enum import IntEnum

import numpy as np
from xframe.anim.blend import Contribution, blend_locals
from xframe.anim.keys import AnimationError, AnimationSet
from xframe.anim.sample import sample_pose
from xframe.anim.srt import LocalPose, decompose_srt
from xframe.anim.tracks import BoundSet, bind_set
from xframe.pose.hierarchy import Hierarchy


class AnimationTimeError(AnimationError):
    """A time, time step or duration that is negative, NaN or infinite."""


class Priority(IntEnum):
    LOW = 0
    HIGH = 1


@dataclass(frozen=True)
class TrackDesc:
    """A track's state, like D3DXTRACK_DESC (per-character values are (C,) arrays)."""

    animation_set: str | None
    priority: Priority
    weight: float | np.ndarray
    speed: float | np.ndarray
    position: float | np.ndarray
    enabled: bool | np.ndarray


@dataclass
class _Fade:
    track: int
    start: float
    duration: float
    w_from: np.ndarray
    w_to: np.ndarray
    disable_at_end: bool


class AnimationController:
    def __init__(self, hierarchy: Hierarchy, animation_sets, *, tracks: int = 2,
                 instances: int | None = None):
        if tracks < 1:
            raise AnimationError(f"a controller needs at least one track, got {tracks}")
        if instances is not None and instances < 1:
            raise AnimationError(f"instances must be at least 1, got {instances}")
        self.hierarchy = hierarchy
        self._sets: list[BoundSet] = [bind_set(hierarchy, s) for s in animation_sets]
        self._batched = instances is not None
        self._c = 1 if instances is None else int(instances)
        s, q, t = decompose_srt(hierarchy.locals)
        self._rest = LocalPose(scale=s, rotation=q, translation=t)
        self._rest_locals = hierarchy.locals
        self._time = 0.0
        self._priority_blend = 1.0
        self._fades: list[_Fade] = []
        self._set_of: list[int] = []
        self._priority: list[Priority] = []
        self._weight = np.zeros((0, self._c))
        self._speed = np.zeros((0, self._c))
        self._position = np.zeros((0, self._c))
        self._enabled = np.zeros((0, self._c), dtype=bool)
        for _ in range(tracks):
            self._add_track()
        # Like a loaded D3DX controller: the first set plays on track 0.
        if self._sets:
            self._set_of[0] = 0
            self._enabled[0] = True
        self._current = 0

    # -- sets and tracks ---------------------------------------------------------------------

    @property
    def animation_sets(self) -> tuple[AnimationSet, ...]:
        return tuple(b.source for b in self._sets)

    @property
    def num_tracks(self) -> int:
        return len(self._set_of)

    @property
    def instances(self) -> int | None:
        return self._c if self._batched else None

    def set_index(self, animation_set: str | int) -> int:
        """Index of a registered set, by name or index; AnimationError naming it otherwise."""
        if isinstance(animation_set, (int, np.integer)):
            if 0 <= animation_set < len(self._sets):
                return int(animation_set)
            raise AnimationError(f"no animation set {animation_set} ({len(self._sets)} sets)")
        for i, b in enumerate(self._sets):
            if b.name == animation_set:
                return i
        names = ", ".join(repr(b.name) for b in self._sets)
        raise AnimationError(f"no animation set named {animation_set!r} (sets: {names})")

    def set_track_animation_set(self, track: int, animation_set: str | int | None) -> None:
        self._set_of[self._track(track)] = -1 if animation_set is None else self.set_index(animation_set)

    def set_track_weight(self, track: int, weight) -> None:
        """Sets the weight (>= 0) and cancels any fade running on the track."""
        k = self._track(track)
        self._weight[k] = self._values(weight, "weight", non_negative=True)
        self._fades = [f for f in self._fades if f.track != k]

    def set_track_speed(self, track: int, speed) -> None:
        self._speed[self._track(track)] = self._values(speed, "speed")

    def set_track_position(self, track: int, position) -> None:
        self._position[self._track(track)] = self._values(position, "position")

    def set_track_enable(self, track: int, enabled) -> None:
        self._enabled[self._track(track)] = np.broadcast_to(np.asarray(enabled, dtype=bool),
                                                            (self._c,))

    def set_track_priority(self, track: int, priority: Priority) -> None:
        self._priority[self._track(track)] = Priority(priority)

    def track_desc(self, track: int) -> TrackDesc:
        k = self._track(track)
        pick = (lambda a: a.copy()) if self._batched else (lambda a: a[0].item())
        s = self._set_of[k]
        return TrackDesc(animation_set=None if s < 0 else self._sets[s].name,
                         priority=self._priority[k], weight=pick(self._weight[k]),
                         speed=pick(self._speed[k]), position=pick(self._position[k]),
                         enabled=pick(self._enabled[k]))

    @property
    def priority_blend(self) -> float:
        """Share of the high-priority tracks over the low ones, in [0, 1] (default 1)."""
        return self._priority_blend

    @priority_blend.setter
    def priority_blend(self, value: float) -> None:
        v = float(value)
        if not 0.0 <= v <= 1.0:
            raise AnimationError(f"priority blend must be in [0, 1], got {value}")
        self._priority_blend = v

    # -- time ----------------------------------------------------------------------------------

    @property
    def time(self) -> float:
        return self._time

    def advance_time(self, dt: float) -> None:
        """Global time and every enabled track's position move on by dt (× the track's speed)."""
        dt = _check_time(dt, "advance_time: dt")
        self._position += dt * self._speed * self._enabled
        self._time += dt
        self._update_fades()

    def set_time(self, t: float) -> None:
        """Jump to global time t: every track's position becomes t × its speed.

        Meant for posing at a given time (capture --time). Fades are re-evaluated at t; one that
        already finished stays finished.
        """
        t = _check_time(t, "set_time: t")
        self._time = t
        self._position = t * self._speed
        self._update_fades()

    def cross_fade(self, to_set: str | int, duration: float) -> int:
        """Fade from the current track to ``to_set`` over ``duration`` seconds; returns its track.

        The new set starts at position 0, speed 1, on a free track (a new one when all are in
        use) with the current track's priority. Its weight ramps linearly from 0 to the current
        track's weight while the current track (and any track still fading out) ramps to 0; at
        the end those are disabled.
        """
        duration = _check_time(duration, "cross_fade: duration")
        target = self.set_index(to_set)
        cur = self._current_track()
        new = self._free_track(exclude=cur)
        fading_in = {f.track: f.w_to for f in self._fades if not f.disable_at_end}
        w_target = fading_in.get(cur, self._weight[cur]) if cur is not None else np.ones(self._c)
        outgoing = {f.track for f in self._fades if f.disable_at_end}
        if cur is not None:
            outgoing.add(cur)
        self._set_of[new] = target
        self._priority[new] = self._priority[cur] if cur is not None else Priority.LOW
        self._position[new] = 0.0
        self._speed[new] = 1.0
        self._enabled[new] = True
        self._weight[new] = 0.0
        self._fades = [f for f in self._fades if f.track not in outgoing | {new}]
        self._fades.append(_Fade(new, self._time, duration, np.zeros(self._c),
                                 np.array(w_target, dtype=np.float64), False))
        for k in sorted(outgoing):
            self._fades.append(_Fade(k, self._time, duration, self._weight[k].copy(),
                                     np.zeros(self._c), True))
        self._current = new
        self._update_fades()
        return new

    # -- output --------------------------------------------------------------------------------

    def local_matrices(self) -> np.ndarray:
        """(N, 4, 4) local matrices, or (C, N, 4, 4) with instances=C."""
        contributions = []
        for k, s in enumerate(self._set_of):
            w = self._weight[k] * self._enabled[k]
            if s < 0 or not (w > 0.0).any():
                continue
            bound = self._sets[s]
            pose = sample_pose(bound, self._position[k])
            contributions.append(Contribution(pose, bound.animated, w,
                                              self._priority[k] == Priority.HIGH))
        m = blend_locals(contributions, self._rest, self._rest_locals, self._priority_blend,
                         self._c)
        return m if self._batched else m[0]

    def world_matrices(self) -> np.ndarray:
        return self.hierarchy.world_matrices(self.local_matrices())

    # -- internals -----------------------------------------------------------------------------

    def _add_track(self) -> int:
        self._set_of.append(-1)
        self._priority.append(Priority.LOW)
        self._weight = np.vstack([self._weight, np.ones((1, self._c))])
        self._speed = np.vstack([self._speed, np.ones((1, self._c))])
        self._position = np.vstack([self._position, np.zeros((1, self._c))])
        self._enabled = np.vstack([self._enabled, np.zeros((1, self._c), dtype=bool)])
        return len(self._set_of) - 1

    def _track(self, track: int) -> int:
        if not (isinstance(track, (int, np.integer)) and 0 <= track < self.num_tracks):
            raise AnimationError(f"no track {track} (the controller has {self.num_tracks})")
        return int(track)

    def _values(self, value, what: str, non_negative: bool = False) -> np.ndarray:
        v = np.broadcast_to(np.asarray(value, dtype=np.float64), (self._c,))
        if not np.all(np.isfinite(v)) or (non_negative and np.any(v < 0.0)):
            need = "finite and >= 0" if non_negative else "finite"
            raise AnimationError(f"track {what} must be {need}, got {value}")
        return v

    def _current_track(self) -> int | None:
        if self._set_of[self._current] >= 0 and self._enabled[self._current].any():
            return self._current
        live = [k for k in range(self.num_tracks)
                if self._set_of[k] >= 0 and self._enabled[k].any()]
        if not live:
            return None
        return max(live, key=lambda k: float(np.sum(self._weight[k] * self._enabled[k])))

    def _free_track(self, exclude: int | None) -> int:
        busy = {f.track for f in self._fades}
        for k in range(self.num_tracks):
            if k != exclude and k not in busy and (self._set_of[k] < 0 or not self._enabled[k].any()):
                return k
        return self._add_track()

    def _update_fades(self) -> None:
        remaining = []
        for f in self._fades:
            u = 1.0 if f.duration == 0.0 else min(max((self._time - f.start) / f.duration, 0.0), 1.0)
            self._weight[f.track] = f.w_from + (f.w_to - f.w_from) * u
            if u >= 1.0:
                if f.disable_at_end:
                    self._enabled[f.track] = False
            else:
                remaining.append(f)
        self._fades = remaining


def _check_time(value, what: str) -> float:
    try:
        v = float(value)
    except (TypeError, ValueError):
        raise AnimationTimeError(f"{what} must be a number of seconds, got {value!r}") from None
    if not np.isfinite(v):
        raise AnimationTimeError(f"{what} must be finite, got {v}")
    if v < 0.0:
        raise AnimationTimeError(f"{what} must be >= 0 seconds, got {v}")
    return v

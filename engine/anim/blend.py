"""Blending sampled poses by track weight and priority, into local matrices.

Per frame and per priority group (low first, then high on top):

- only tracks whose set animates the frame contribute, each with its weight w >= 0;
- W = sum of those weights. The group's pose is (sum w·X + max(0, 1 - W)·B) / max(W, 1), where
  B is what lies beneath (the rest pose for the low group, the low result for the high group):
  total weights of 1 or more are a weighted mean, less than 1 lets B show through;
- scale and translation blend linearly; rotation is the normalised weighted sum of quaternions,
  each first flipped onto B's hemisphere (q and -q are one rotation);
- high-priority weights are multiplied by the priority blend, so 1 puts the high tracks fully
  over the low ones and 0 hides them.

A frame no contributing track animates keeps its FrameTransformMatrix exactly (it is not
rebuilt from a decomposition, so shear and mirrors survive).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from xframe import d3dx
from xframe.anim.srt import LocalPose


@dataclass(frozen=True, eq=False)
class Contribution:
    pose: LocalPose         # (C, N, ...) sampled pose
    animated: np.ndarray    # (N,) bool: frames the track's set has keys for
    weight: np.ndarray      # (C,) effective weight (0 where the track is disabled)
    high: bool              # priority group


def blend_locals(contributions, rest: LocalPose, rest_locals: np.ndarray,
                 priority_blend: float, instances: int) -> np.ndarray:
    """(C, N, 4, 4) float32 local matrices from the weighted contributions."""
    n = rest_locals.shape[0]
    if len(contributions) == 1:
        only = contributions[0]
        if (only.weight == 1.0).all() and (not only.high or priority_blend == 1.0):
            # One track at full weight: the blend would return its pose unchanged.
            m = only.pose.matrices()
            return np.where(only.animated[:, None, None], m, rest_locals).astype(np.float32)
    base = [np.broadcast_to(a, (instances,) + a.shape) for a in
            (rest.scale, rest.rotation, rest.translation)]
    covered = np.zeros((instances, n), dtype=bool)
    for high in (False, True):
        group = [c for c in contributions if c.high == high]
        if not group:
            continue
        scale = 1.0 if not high else float(priority_blend)
        base, hit = _blend_group(group, base, scale)
        covered |= hit
    if not covered.any():
        return np.broadcast_to(rest_locals, (instances, n, 4, 4)).astype(np.float32)
    m = d3dx.matrix_from_srt(*base)
    return np.where(covered[..., None, None], m, rest_locals).astype(np.float32)


def _blend_group(group, base, weight_scale: float):
    b_s, b_r, b_t = base
    total = 0.0
    acc_s = acc_t = acc_r = 0.0
    for c in group:
        w = (c.weight * weight_scale)[:, None] * c.animated[None, :]
        # Flip each quaternion onto the hemisphere of the one beneath before summing.
        sign = np.where(np.sum(c.pose.rotation * b_r, axis=-1) < 0.0, -1.0, 1.0)
        acc_s = acc_s + w[..., None] * c.pose.scale
        acc_t = acc_t + w[..., None] * c.pose.translation
        acc_r = acc_r + (w * sign)[..., None] * c.pose.rotation
        total = total + w
    under = np.maximum(0.0, 1.0 - total)[..., None]
    norm = np.maximum(total, 1.0)[..., None]
    s = (acc_s + under * b_s) / norm
    t = (acc_t + under * b_t) / norm
    r = acc_r + under * b_r
    length = np.linalg.norm(r, axis=-1, keepdims=True)
    # Opposite rotations with equal weights cancel; keep what lies beneath then.
    ok = length > 1e-12
    r = np.where(ok, r / np.where(ok, length, 1.0), b_r)
    return (s, r, t), total > 0.0

"""What ``xframe info`` reports about a loaded file: one dict, the keys tests rely on."""
from __future__ import annotations

from .model import XFile


def summary(xf: XFile) -> dict:
    return {
        "format": xf.header.format,
        "float_bits": xf.header.float_bits,
        "version": xf.header.version,
        "frames": xf.counts.get("Frame", 0),
        "meshes": [{
            "name": m.name,
            "frame": m.frame,
            "vertices": len(m.positions),
            "faces": len(m.face_sizes),
            "face_corners": int(m.face_sizes.sum()),
            "triangles": len(m.triangles),
            "materials": len(m.materials),
            "skin_weights": len(m.skin_weights),
            "normals": 0 if m.normals is None else len(m.normals),
            "texcoords": 0 if m.texcoords is None else len(m.texcoords),
            "colors": m.color_count,
        } for m in xf.meshes],
        "animation_sets": [{
            "name": s.name,
            "animations": len(s.animations),
            "key_tracks": sum(len(a.keys) for a in s.animations),
            "key_types": {kind: sum(1 for a in s.animations for k in a.keys if k.kind == kind)
                          for kind in ("rotation", "scale", "position", "matrix")},
            "ticks_per_second": s.ticks_per_second,
            "ticks_per_second_source": s.ticks_per_second_source,
            "duration_ticks": s.duration_ticks,
        } for s in xf.animation_sets],
        "templates": list(xf.templates),
        "unknown_objects": dict(sorted(xf.unknown_objects.items())),
        "textures": [{"name": t.name, "resolved": None if t.resolved is None else str(t.resolved)}
                     for t in xf.textures],
    }


def frame_tree(xf: XFile) -> list[str]:
    """Indented lines: each frame with its meshes, children below their parent."""
    lines = []
    for root in xf.frames:
        stack = [(root, 0)]
        while stack:
            frame, depth = stack.pop()
            meshes = ", ".join(f"{m.name or '(unnamed mesh)'} ({len(m.positions)} vertices, "
                               f"{len(m.face_sizes)} faces)" for m in frame.meshes)
            lines.append("  " * depth + (frame.name or "(unnamed frame)")
                         + (f"  [{meshes}]" if meshes else ""))
            stack.extend((c, depth + 1) for c in reversed(frame.children))
    return lines

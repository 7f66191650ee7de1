"""Local -> world matrices over a frame hierarchy, and bone palettes (NumPy only)."""

from engine.pose.hierarchy import Hierarchy, HierarchyError
from engine.pose.palette import palette

__all__ = ["Hierarchy", "HierarchyError", "palette"]

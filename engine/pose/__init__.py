"""Local -> world matrices over a frame hierarchy, and bone palettes (NumPy only)."""

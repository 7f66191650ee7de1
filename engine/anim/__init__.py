"""Keyframe tracks, sampling and the animation controller (NumPy only)."""

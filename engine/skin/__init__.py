"""Skin data: per-vertex influences and the CPU (SOFTWARE) skinning reference."""

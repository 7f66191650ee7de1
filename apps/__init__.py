"""Thin front-ends over the engine: cli, capture, viewer, walkthrough, info, bench."""

"""xframe's engine: .x loading, scene, animation, render graph and GPU back end."""

__version__ = "0.1.0"

"""WGSL sources (installed as the package ``xframe_shaders``); see engine.gpu.shaders."""

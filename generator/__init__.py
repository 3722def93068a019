"""wavebench generator: scene model (plain Python) and its Blender back-end (generator.blender)."""
__version__ = "0.1.0"

"""The Blender back-end: the only package that imports bpy. Runs inside the render worker."""

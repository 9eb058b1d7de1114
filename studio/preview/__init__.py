"""The 3D preview: a moderngl renderer (no Qt) and the Qt widget that hosts it."""

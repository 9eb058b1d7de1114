"""Pipelines over the formats: a project loaded and spoken, exported to every format, and motion
files imported into a project (the layer between the formats and the composer)."""

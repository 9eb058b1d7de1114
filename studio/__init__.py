"""The virtual-human animation studio: EML projects, H-Anim characters, multi-track timelines."""

__version__ = "0.1.0"

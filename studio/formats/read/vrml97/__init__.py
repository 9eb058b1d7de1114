"""The studio's VRML97 reader: `read(path)` gives a `VrmlScene` of generic nodes (tokens,
nodes and the parser are its modules)."""

from studio.formats.read.vrml97.nodes import VrmlScene
from studio.formats.read.vrml97.reader import parse, parse_bytes, read

__all__ = ["VrmlScene", "parse", "parse_bytes", "read"]

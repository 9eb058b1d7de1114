"""The writers: each turns what the exporters share (the sampled world, or the project and its
schedule) into one file's bytes — VRML97 (`vrml97/`), X3D, BML and a MOHO switch file."""

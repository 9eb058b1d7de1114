"""File formats, one module per format: EML projects now; VRML97, X3D, BVH, BML, MOHO later."""

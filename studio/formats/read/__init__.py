"""The readers of worlds and motion other tools wrote: VRML97 (`vrml97/`), X3D (`x3d`), BVH
(`bvh`), and the humanoid animation both scene-graph readers share (`humanoid_motion`)."""

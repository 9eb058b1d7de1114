"""The environment director: points of interest, emotions, camera, lights, music."""

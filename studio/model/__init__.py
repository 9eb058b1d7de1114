"""The domain model: projects, characters, props, tracks, clips, keys, relations. No I/O, no Qt."""

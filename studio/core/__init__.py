"""The studio's base layer: time, ids, errors with places, atomic files. Pure Python."""

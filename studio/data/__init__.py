"""Data files of the studio (schema, libraries), read through importlib.resources."""

"""File formats: EML projects (`eml/`), the readers of worlds and motion (`read/`), the world
the exports sample once (`world/`) and the writers of each export (`write/`)."""

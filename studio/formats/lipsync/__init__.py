"""The lip-sync tools' files: Papagayo-NG projects (.pgo), Rhubarb Lip Sync's TSV/XML/JSON and
MOHO switch files (.dat), read onto a character's lanes and written from them."""

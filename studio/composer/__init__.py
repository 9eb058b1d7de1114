"""The natural-language composer: text to edit commands."""

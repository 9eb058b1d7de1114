"""Edits as commands with do() and undo(), for the studio's undo stack and the composer."""

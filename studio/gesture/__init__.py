"""Gesticulation: hand shapes, gesture keys, inverse kinematics."""

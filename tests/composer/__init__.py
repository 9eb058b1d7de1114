"""Tests of studio.composer."""

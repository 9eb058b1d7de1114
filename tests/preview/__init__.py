"""Tests of the 3D preview: off-screen renders checked by their pixels."""

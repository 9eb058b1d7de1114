"""The multi-track timeline view (pyqtgraph)."""

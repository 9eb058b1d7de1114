"""The Qt studio: main window, docks and the session that binds them to the model."""

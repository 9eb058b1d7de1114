"""The animation engine: H-Anim humanoids, motion library, registration table, evaluation."""

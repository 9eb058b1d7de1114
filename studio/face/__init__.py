"""The face model: visemes, expressions, co-articulation."""

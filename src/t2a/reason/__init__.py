"""Reasoning: which labeled faces get panels (VLM tasks, heuristic, baselines, feedback)."""

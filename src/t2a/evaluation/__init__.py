"""Evaluation: the paper's statistics from raw judgments, and the assigner benchmark."""

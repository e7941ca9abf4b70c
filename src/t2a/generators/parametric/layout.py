"""Where legs stand: points on a rectangle's corners or around a circle (metres, plan view)."""

from __future__ import annotations

import numpy as np

__all__ = ["circle_points", "rectangle_points"]


def rectangle_points(half_w: float, half_d: float, n: int) -> np.ndarray:
    """``n`` leg positions (n, 2) under a rectangle of half sizes ``half_w`` x ``half_d``.

    Four go on the corners; three put two at the front corners and one at the
    back middle; more are spread evenly along the front and back edges.
    """
    if n <= 1:
        return np.zeros((1, 2))
    if n == 2:
        return np.array([[-half_w, 0.0], [half_w, 0.0]])
    if n == 3:
        return np.array([[-half_w, -half_d], [half_w, -half_d], [0.0, half_d]])
    n_front, n_back = n - n // 2, n // 2
    front = np.column_stack([np.linspace(-half_w, half_w, n_front), np.full(n_front, -half_d)])
    back = np.column_stack([np.linspace(-half_w, half_w, n_back), np.full(n_back, half_d)])
    return np.vstack([front, back])


def circle_points(radius: float, n: int, phase: float = 0.0) -> np.ndarray:
    """``n`` points (n, 2) evenly around a circle, the first at angle ``phase`` (radians)."""
    if n <= 1:
        return np.zeros((1, 2))
    angles = phase + np.arange(n) * 2 * np.pi / n
    return radius * np.column_stack([np.cos(angles), np.sin(angles)])

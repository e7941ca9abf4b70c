"""Reasoning: which labeled faces get panels (VLM tasks, heuristic, baselines, feedback).

`assign` and `feedback` run any registered assigner on an `AssignContext`
(`context`); the built-in ones are the offline `heuristic` (subpackage
`heuristic`), the paper's `vlm` method (subpackage `vlm`) and the `rule` and
`random` baselines (`baselines`). Nothing is imported until a module is used.
"""

"""The join of task and motion: scenes, skills, refinement with backtracking, the checker.

It imports ``tamp.task`` and ``tamp.motion``; neither imports it.
"""

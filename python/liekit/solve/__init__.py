"""Least squares on Lie groups: pose graphs, g2o files, solvers (issue 14).

Skeleton: filled in by the pose-graph work (``docs/solve.md``).
"""

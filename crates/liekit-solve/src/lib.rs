//! Sparse nonlinear least squares on Lie groups: pose-graph optimization
//! (issue 14). Skeleton: the solver helper fills it in.

//! Choice of the adaptive integrator: DOPRI5 (default) or DOP853 — `sdu-ode`'s [`Method`]
//! and its run-time choice [`Solver`], re-exported where the twin's callers look for them.
//!
//! DOPRI5 suits moderate tolerances and inputs with kinks (bump edges, contact events);
//! DOP853 needs far fewer right-hand-side calls at tight tolerances on smooth stretches
//! (see `sdu-ode`'s docs and `docs/benchmarks.md`).

pub use sdu_ode::{Method, Solver, UnknownMethod};

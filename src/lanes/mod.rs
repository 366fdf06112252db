//! Numbers several at a time: the [`Lanes`] trait the column kernel is written over, its
//! plain (`f64`, `f32`) and SIMD ([`F64s`], [`F32s`], from `pulp`) forms, and the run-time
//! choice of the widest lanes the CPU has ([`SimdLevel`], [`Ladder`]).

mod ladder;
mod pair;
mod precision;
mod real;
mod wide;

pub use ladder::{Ladder, LadderOp, LadderPrecision, SimdLevel};
pub use pair::Pair;
pub use precision::Precision;
pub use real::{cbrt_newton, Lanes, Real, CBRT_MAGIC_F32, CBRT_MAGIC_F64, MAX_LANES};
pub use wide::{F32s, F64s, M32s, M64s};

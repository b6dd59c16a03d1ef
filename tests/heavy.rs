//! The checks `.ci/run` runs in release mode: the soundness sweep (a sample by default, every
//! assembly with `SATISFICE_SOUNDNESS_ALL=1`) and the emitted winner replayed on ../shared's
//! environments and a sample of RESULTS.md's record reproduced (both ignored by default). Apart from `tests/main.rs` so the release build compiles
//! only these.

#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::panic,
    reason = "tests fail by panicking"
)]

mod emitted;
mod reproduce;
mod soundness;

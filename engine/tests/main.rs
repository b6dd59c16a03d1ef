//! The engine's integration tests, one binary (the allocation test, which installs a counting
//! global allocator, is its own: `tests/alloc.rs`).

#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::panic,
    reason = "tests fail by panicking"
)]

mod common;

mod components;
mod differential;
mod host;
mod literature;
mod paper;
mod properties;
mod validate;

//! The benches' four programs compiled ahead of time: the modules in `benches/generated/`,
//! which `tests/generated.rs` writes from `common::generated_programs` (and keeps fresh).

#![allow(dead_code, reason = "each bench uses some of these")]

/// Decide-On-Objects.
pub mod objects {
    include!("generated/objects.rs");
}
/// Decide-On-Room with take-the-best.
pub mod room {
    include!("generated/room.rs");
}
/// Decide-On-Room with a fixed cue order.
pub mod fixed_room {
    include!("generated/fixed_room.rs");
}
/// Take-the-best inside a one-room decision.
pub mod one_room {
    include!("generated/one_room.rs");
}

// Included by `build.rs` and by `lib.rs`, so the coverage lists and the test name steps alike.

/// A lowered step as the coverage lists name it: its `Debug` form, with a meta-decision's
/// sub-program as 0 (as the library model lowers it; a program numbers it otherwise).
pub fn step_name(step: satisfice_engine::program::Step) -> String {
    use satisfice_engine::program::{Step, SubProgramId, UpdateCues};
    match step {
        Step::UpdateCues(UpdateCues::TakeTheBest { .. }) => format!(
            "{:?}",
            Step::UpdateCues(UpdateCues::TakeTheBest {
                decision: SubProgramId(0)
            })
        ),
        s => format!("{s:?}"),
    }
}

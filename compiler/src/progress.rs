//! Progress: what an assembly does after an iteration whose choice was rejected.
//!
//! Requirement reasoning says which sizes an assembly can accept; it does not say whether the
//! loop gets anywhere once ACCEPT says no. This module classifies each UPDATE_ALTERNATIVES and
//! UPDATE_CUES step by what it does to the next iteration ([`Motion`]) and an assembly by the
//! two together ([`Progress`]). Selection prefers assemblies that move on (among admissible
//! ones, before the widest set of sizes), and `check` warns when the selected one gives up
//! while the gap has quality thresholds (`lint::gives-up`) or repeats itself
//! (`lint::no-progress`). The analysis is static: it reads the lowered steps, never data.

use satisfice_engine::program::{
    Accept, KeepPolicy, Limit, Step, Take, TakeCount, UpdateAlternatives, UpdateCues,
};

/// What a step of UPDATE_ALTERNATIVES or UPDATE_CUES does to the iteration after a rejection.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Motion {
    /// The next iteration has nothing: `keep none` with unlimited capacity fetched every
    /// alternative at once, `fetch` without reuse added every cue at once. The decision is
    /// rejected for want of alternatives or cues.
    Empties,
    /// The same set again: `keep all`, `fetch` with reuse and unlimited additions.
    Same,
    /// The previous choice only: `keep taken` with unlimited capacity.
    Narrows,
    /// Something new: limited capacity or additions, take-the-best's next cue, an ordered
    /// fetch one batch at a time.
    Changes,
    /// The rejected choice is dropped and the rest kept: `keep_untaken`.
    DropsRejected,
    /// A host component, or a slot this analysis does not read.
    Unknown,
}

/// What a whole assembly does after a rejected iteration, worst first. Repeating is worse
/// than giving up: it ends the same way (rejected), only after every iteration the limit
/// allows.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Progress {
    /// Every iteration repeats the first, so a rejected choice is rejected until the limit.
    Repeats,
    /// The second iteration has no alternatives or no cues: one rejection ends the decision.
    GivesUp,
    /// Iterations differ, in a way that depends on the data.
    Changes,
    /// Each rejected choice is dropped while the cues stay, so the loop works down the
    /// ranking to the best choice that ACCEPT accepts; or ACCEPT never rejects.
    MovesOn,
}

impl Progress {
    /// The level in words, for explanations.
    pub fn describe(self) -> &'static str {
        match self {
            Progress::Repeats => "repeats the same iteration until the limit",
            Progress::GivesUp => "gives up (no alternatives or no cues are left)",
            Progress::Changes => "changes the alternatives or cues, as the data decide",
            Progress::MovesOn => "moves on to the next-best choice (or ACCEPT never rejects)",
        }
    }
}

/// The motion of a lowered step (of UPDATE_ALTERNATIVES or UPDATE_CUES). `validities` says
/// whether the gap has a cue with a validity: take-the-best fetches nothing without one.
pub fn motion(step: &Step, validities: bool) -> Motion {
    match step {
        Step::UpdateAlternatives(UpdateAlternatives::Keep { policy, capacity }) => {
            match (policy, capacity) {
                (KeepPolicy::None, Limit::Unlimited) => Motion::Empties,
                (KeepPolicy::All, _) => Motion::Same,
                (KeepPolicy::Taken, Limit::Unlimited) => Motion::Narrows,
                _ => Motion::Changes,
            }
        }
        Step::UpdateAlternatives(UpdateAlternatives::KeepUntaken { .. }) => Motion::DropsRejected,
        Step::UpdateCues(
            UpdateCues::Fetch { reuse, iter_add }
            | UpdateCues::FetchOrdered {
                reuse, iter_add, ..
            },
        ) => match (reuse, iter_add) {
            (false, Limit::Unlimited) => Motion::Empties,
            (true, Limit::Unlimited) => Motion::Same,
            _ => Motion::Changes,
        },
        Step::UpdateCues(UpdateCues::TakeTheBest { .. }) if validities => Motion::Changes,
        Step::UpdateCues(UpdateCues::TakeTheBest { .. }) => Motion::Empties,
        _ => Motion::Unknown,
    }
}

/// The progress of an assembly from the motions of its first two slots, whether its ACCEPT
/// can reject, and whether its TAKE always takes exactly one.
pub fn progress(
    alternatives: Motion,
    cues: Motion,
    accept_rejects: bool,
    takes_one: bool,
) -> Progress {
    if !accept_rejects {
        return Progress::MovesOn;
    }
    match (alternatives, cues) {
        (Motion::Empties, _) | (_, Motion::Empties) => Progress::GivesUp,
        (Motion::DropsRejected, Motion::Same) => Progress::MovesOn,
        (Motion::Same, Motion::Same) => Progress::Repeats,
        // Keeping the one alternative taken, with the same cues, takes it again.
        (Motion::Narrows, Motion::Same) if takes_one => Progress::Repeats,
        _ => Progress::Changes,
    }
}

/// The progress of seven lowered steps in loop order (`None` for a host component's), for a
/// gap with (`validities`) or without a cue that declares a validity.
pub fn of_steps(steps: [Option<&Step>; 7], validities: bool) -> Progress {
    let accept_rejects = !matches!(steps[6], Some(Step::Accept(Accept::Always)));
    let takes_one = matches!(
        steps[5],
        Some(Step::Take(Take::TakeBest {
            n: TakeCount::One,
            ..
        }))
    );
    let motion_of = |s: Option<&Step>| s.map_or(Motion::Unknown, |s| motion(s, validities));
    progress(
        motion_of(steps[0]),
        motion_of(steps[1]),
        accept_rejects,
        takes_one,
    )
}

/// The most progress an assembly can make once its UPDATE_ALTERNATIVES and UPDATE_CUES
/// choices are fixed, whatever TAKE and ACCEPT turn out to be; `always` says whether an ACCEPT
/// that never rejects is still possible.
pub fn upper_bound(
    alternatives: &crate::model::Choice,
    cues: &crate::model::Choice,
    validities: bool,
    always: bool,
) -> Progress {
    if always {
        return Progress::MovesOn;
    }
    let motion_of = |c: &crate::model::Choice| {
        c.step
            .as_ref()
            .map_or(Motion::Unknown, |s| motion(s, validities))
    };
    progress(motion_of(alternatives), motion_of(cues), true, false)
}

/// The progress of an assembly of choices (see [`of_steps`] for `validities`).
pub fn of_assembly(assembly: &[&crate::model::Choice; 7], validities: bool) -> Progress {
    of_steps(
        std::array::from_fn(|s| assembly[s].step.as_ref()),
        validities,
    )
}

/// Whether a gap has a cue (not a meta cue) that declares a validity.
pub fn has_validities(gap: &crate::manifest::Gap) -> bool {
    gap.cues
        .iter()
        .any(|c| c.meta.is_none() && c.validity.is_some())
}

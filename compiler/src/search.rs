//! Constraint search over the library model: every valid assembly, and which are admissible.
//!
//! The variables are the seven slots; a slot's values are its [`Choice`]s (a component with a
//! value for each of its parameters, so parameters are active only when their component is
//! chosen). The constraints are the components' declared incompatibilities. [`search`] walks
//! the space depth-first in slot order and calls back for every solution; the admissibility
//! test of `docs/semantics.md` §6 ([`Requirement::admits`]) is a filter over solutions, and
//! [`first`] finds the first solution that passes one, pruning branches whose sizes are
//! already empty.

use crate::manifest::Gap;
use crate::model::{Choice, Library, SizeSet, required_sizes};
use crate::progress::{self, Progress};

/// What a gap requires of an assembly, in the model's terms.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Requirement {
    /// The sizes an accepted choice may have.
    pub sizes: SizeSet,
    /// Whether the gap has quality thresholds (which a component must enforce).
    pub quality: bool,
    /// Whether the gap has a cue with a validity, which take-the-best needs to make progress
    /// ([`crate::progress`]); it does not bear on admissibility.
    pub validities: bool,
}

impl Requirement {
    /// No requirement at all.
    pub const NONE: Requirement = Requirement {
        sizes: SizeSet::ALL,
        quality: false,
        validities: true,
    };

    /// The requirement of a gap, or `None` when its size bound is too large for the model.
    pub fn of(gap: &Gap) -> Option<Requirement> {
        Some(Requirement {
            sizes: required_sizes(gap)?,
            quality: !gap.requirements.quality.is_empty(),
            validities: progress::has_validities(gap),
        })
    }

    /// Whether an assembly (one choice per slot) is admissible: the sizes it can accept are
    /// not empty and lie within the required ones, and a component enforces any quality
    /// requirement.
    pub fn admits(&self, assembly: &[&Choice; 7]) -> bool {
        let sizes = sizes_of(assembly);
        !sizes.is_empty()
            && sizes.within(self.sizes)
            && (!self.quality || assembly.iter().any(|c| c.enforces_quality))
    }
}

/// The sizes an accepted choice of this assembly can have: the intersection of every
/// component's size guarantee.
pub fn sizes_of(assembly: &[&Choice; 7]) -> SizeSet {
    assembly.iter().fold(SizeSet::ALL, |s, c| s.and(c.sizes))
}

/// Whether the search goes on after a solution.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Flow {
    /// Look for more.
    Continue,
    /// Stop here.
    Stop,
}

/// Calls `visit` with every valid assembly of `domains` (the choices allowed per slot), in
/// slot order with each slot's choices in their given order. Returns whether it was stopped.
pub fn search<'c>(
    lib: &Library,
    domains: &[Vec<&'c Choice>; 7],
    mut visit: impl FnMut(&[&'c Choice; 7]) -> Flow,
) -> bool {
    let first: Vec<&Choice> = domains.iter().filter_map(|d| d.first().copied()).collect();
    let Ok(mut current) = <[&Choice; 7]>::try_from(first) else {
        return false;
    };
    descend(lib, domains, 0, &mut current, &mut visit) == Flow::Stop
}

fn descend<'c>(
    lib: &Library,
    domains: &[Vec<&'c Choice>; 7],
    slot: usize,
    current: &mut [&'c Choice; 7],
    visit: &mut dyn FnMut(&[&'c Choice; 7]) -> Flow,
) -> Flow {
    let Some(domain) = domains.get(slot) else {
        return visit(current);
    };
    for &choice in domain {
        if !fits(lib, current, slot, choice) {
            continue;
        }
        if let Some(slot_value) = current.get_mut(slot) {
            *slot_value = choice;
        }
        if descend(lib, domains, slot + 1, current, visit) == Flow::Stop {
            return Flow::Stop;
        }
    }
    Flow::Continue
}

/// The first admissible assembly of `domains` in order.
pub fn first<'c>(
    lib: &Library,
    domains: &[Vec<&'c Choice>; 7],
    requirement: &Requirement,
) -> Option<[&'c Choice; 7]> {
    seek(lib, domains, requirement, Goal::First)
}

/// The admissible assembly of `domains` that makes the most progress after a rejected
/// iteration ([`Progress`]), and of those the one that accepts the most sizes (its set S,
/// which lies within the requirement, is largest); among equals, the first in order.
pub fn best<'c>(
    lib: &Library,
    domains: &[Vec<&'c Choice>; 7],
    requirement: &Requirement,
) -> Option<[&'c Choice; 7]> {
    // One search per level of progress, the highest first; each cuts every branch whose
    // first two slots cannot reach its level, so the levels above the best achievable cost
    // little.
    [
        Progress::MovesOn,
        Progress::Narrows,
        Progress::Changes,
        Progress::GivesUp,
        Progress::Repeats,
        Progress::DropsBest,
    ]
    .into_iter()
    .find_map(|level| seek(lib, domains, requirement, Goal::Widest(level)))
}

/// What a pruned search looks for.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Goal {
    /// The first admissible assembly.
    First,
    /// Of the admissible assemblies with this progress, the one with the largest S, the first
    /// of those.
    Widest(Progress),
}

/// Depth-first search in slot order for an admissible assembly. A branch is cut when the sizes
/// it can still accept within the requirement are none (sizes only shrink down a branch), or,
/// for [`Goal::Widest`], when it cannot accept more sizes than the best found so far, or when
/// its first two slots cannot make the progress sought.
fn seek<'c>(
    lib: &Library,
    domains: &[Vec<&'c Choice>; 7],
    requirement: &Requirement,
    goal: Goal,
) -> Option<[&'c Choice; 7]> {
    let first: Vec<&Choice> = domains.iter().filter_map(|d| d.first().copied()).collect();
    let mut current = <[&Choice; 7]>::try_from(first).ok()?;
    let mut found = None;
    // Whether an ACCEPT that never rejects can be part of an admissible assembly: one is a
    // candidate, and any quality threshold could be enforced by another slot.
    // (`size` never rejects when the sizes before it fit, so it counts too.)
    let always = domains[6].iter().any(|c| {
        matches!(
            c.step,
            Some(satisfice_engine::program::Step::Accept(
                satisfice_engine::program::Accept::Always
                    | satisfice_engine::program::Accept::Size { .. }
            ))
        )
    }) && (!requirement.quality
        || domains[..6].iter().flatten().any(|c| c.enforces_quality));
    let search = Search {
        lib,
        domains,
        requirement,
        goal,
        always,
    };
    search.from(0, SizeSet::ALL, &mut current, &mut found);
    found.map(|(assembly, _)| assembly)
}

/// One pruned search's fixed parts.
struct Search<'s, 'c> {
    lib: &'s Library,
    domains: &'s [Vec<&'c Choice>; 7],
    requirement: &'s Requirement,
    goal: Goal,
    /// Whether an ACCEPT that may never reject is still possible (see [`seek`]).
    always: bool,
}

impl<'c> Search<'_, 'c> {
    fn from(
        &self,
        slot: usize,
        sizes: SizeSet,
        current: &mut [&'c Choice; 7],
        found: &mut Option<([&'c Choice; 7], u32)>,
    ) {
        let requirement = self.requirement;
        if let (Goal::Widest(level), 2) = (self.goal, slot) {
            let reachable = progress::upper_bound(
                current[0],
                current[1],
                requirement.validities,
                self.always && self.accept_route(current, sizes),
            );
            if reachable < level {
                return;
            }
        }
        // With every slot but ACCEPT fixed: a level the first two slots cannot reach on their
        // own is reached only through an ACCEPT that never rejects, whose S is then what the
        // slots before it produce: that must lie within the requirement, and they must enforce
        // any threshold (`always` and `size` enforce none).
        if let (Goal::Widest(level), 6) = (self.goal, slot) {
            let alone =
                progress::upper_bound(current[0], current[1], requirement.validities, false);
            let through_accept = level == Progress::MovesOn
                && sizes.within(requirement.sizes)
                && (!requirement.quality || current[..6].iter().any(|c| c.enforces_quality));
            if alone < level && !through_accept {
                return;
            }
        }
        let Some(domain) = self.domains.get(slot) else {
            let wanted = match self.goal {
                Goal::First => true,
                Goal::Widest(level) => {
                    progress::of_assembly(current, requirement.validities) == level
                }
            };
            if wanted && requirement.admits(current) {
                let count = sizes.breadth();
                if found.is_none_or(|(_, best)| count > best) {
                    *found = Some((*current, count));
                }
            }
            return;
        };
        for &choice in domain {
            let narrowed = sizes.and(choice.sizes);
            // The final S lies within both, so this bounds its size.
            let bound = narrowed.and(requirement.sizes).breadth();
            let beaten = matches!(self.goal, Goal::Widest(_))
                && found.is_some_and(|(_, best)| bound <= best);
            let empty = narrowed.and(requirement.sizes).is_empty();
            if empty || beaten || !fits(self.lib, current, slot, choice) {
                continue;
            }
            if let Some(slot_value) = current.get_mut(slot) {
                *slot_value = choice;
            }
            self.from(slot + 1, narrowed, current, found);
            if self.goal == Goal::First && found.is_some() {
                return;
            }
        }
    }
}

impl Search<'_, '_> {
    /// With UPDATE_ALTERNATIVES and UPDATE_CUES fixed (`sizes` what they allow): whether an
    /// ACCEPT that never rejects can still make an admissible assembly. Its S is then what the
    /// first six slots produce, so some TAKE must bring that within the requirement and, with
    /// thresholds, some slot must enforce them. Exact when ASSESS, AGGREGATE and ORDER
    /// guarantee nothing (the shipped libraries); otherwise it assumes the route is open.
    fn accept_route(&self, current: &[&Choice; 7], sizes: SizeSet) -> bool {
        let middle = self.domains[2..5].iter().flatten();
        if middle
            .clone()
            .any(|c| c.sizes != SizeSet::ALL || c.enforces_quality)
        {
            return true;
        }
        let enforced = current[..2].iter().any(|c| c.enforces_quality);
        self.domains[5].iter().any(|t| {
            sizes.and(t.sizes).within(self.requirement.sizes)
                && (!self.requirement.quality || enforced || t.enforces_quality)
        })
    }
}

/// Whether `choice` for `slot` is compatible with the choices of the slots before it.
fn fits(lib: &Library, current: &[&Choice; 7], slot: usize, choice: &Choice) -> bool {
    current.iter().take(slot).all(|earlier| {
        lib.components
            .get(choice.component)
            .is_none_or(|c| !c.incompatible.contains(&earlier.component))
    })
}

/// Figures about a space of assemblies.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Census {
    /// Choices per slot.
    pub per_slot: [usize; 7],
    /// Valid assemblies.
    pub total: u64,
    /// The most parameters active in one assembly.
    pub max_active_params: usize,
    /// Assemblies admissible for the requirement given to [`census`].
    pub admissible: u64,
}

/// Counts a space: every valid assembly, the most active parameters, and the admissible ones.
pub fn census(lib: &Library, domains: &[Vec<&Choice>; 7], requirement: &Requirement) -> Census {
    let mut census = Census::default();
    for (n, d) in census.per_slot.iter_mut().zip(domains.iter()) {
        *n = d.len();
    }
    search(lib, domains, |a| {
        census.total += 1;
        let active: usize = a.iter().map(|c| c.values.len()).sum();
        census.max_active_params = census.max_active_params.max(active);
        if requirement.admits(a) {
            census.admissible += 1;
        }
        Flow::Continue
    });
    census
}

/// Every choice of every slot, as search domains.
pub fn full_domains(options: &crate::model::Options) -> [Vec<&Choice>; 7] {
    std::array::from_fn(|s| {
        options
            .slots
            .get(s)
            .map(|list| list.iter().collect())
            .unwrap_or_default()
    })
}

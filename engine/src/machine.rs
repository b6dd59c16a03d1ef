//! The machine: runs a [`Program`] on a problem, with a seed the caller controls.
//!
//! A [`Machine`] owns every buffer a run needs (choice sets, working sets, matrices, ranks,
//! scratch), one frame per nesting depth, and reuses them across runs, so once it has run a
//! decision of a given size it runs it again without allocating. Each iteration walks the
//! sub-program's states, dispatching each step with a `match`; `take_the_best` runs its
//! meta-decision in the next frame; a host component's step calls the implementation the
//! program was validated with and checks what it wrote against the guarantees requirement
//! reasoning trusted ([`crate::host`]). Runs are deterministic: the same program, cues, seed
//! and remembered cue orders give the same decision and the same trace.
//!
//! The machine also holds the one piece of state that outlives a run: the cue order of
//! Take-The-Last (`take_the_last`, [`crate::program::CueOrder::Last`]), remembered per
//! validated program and decision. [`Machine::forget`] clears it.

use crate::RejectReason;
use crate::components::{self, Scratch};
use crate::cue::{Cue, CueError};
use crate::host::{Component, Inputs, Params};
use crate::observe::{Event, NoObserver, Observer};
use crate::program::{
    Accept, Aggregate, AlternativesSpec, CueOrder, EmptyReason, HostSpec, HostStep, KeepPolicy,
    MetaCueKind, Program, Step, SubProgram, SubProgramId, Take, Transition, UpdateAlternatives,
    UpdateCues,
};
use crate::rng::Rng;
use crate::special;
use crate::valid::{Binding, ValidProgram};
use std::collections::HashMap;

/// The outcome of a run, borrowing the machine's buffers.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Decision<'m> {
    /// The choice A', as indices into the entry gap's alternatives, in choice-set order. For
    /// a rejected decision, the last choice made (empty when no iteration chose, a cue or
    /// component failed, or meta-decisions nested too deep): a loop that ran out of
    /// alternatives or cues, repeated itself or reached its limit reports the choice its last
    /// ACCEPT rejected, and [`Decision::unmet`] says why.
    pub choice: &'m [u32],
    /// Whether the choice was accepted.
    pub accepted: bool,
    /// Why the decision was rejected.
    pub reason: Option<&'m RejectReason>,
    /// For a rejected decision with a last choice: what that choice failed, as ACCEPT found
    /// it (its size, or a member below a threshold). `None` when the decision was accepted,
    /// had no choice, faulted, or its ACCEPT is a host component.
    pub unmet: Option<crate::Unmet>,
    /// Iterations of the entry decision.
    pub iterations: u32,
    /// How many nested (meta-)decisions ran.
    pub nested_runs: u32,
}

/// [`Decision::unmet`] from the entry frame's last finding: kept only for a rejection that is
/// no fault and leaves a choice.
pub(crate) fn unmet_of(
    reason: Option<&RejectReason>,
    choice: &[u32],
    unmet: Option<crate::Unmet>,
) -> Option<crate::Unmet> {
    match reason {
        Some(r) if !r.is_fault() && !choice.is_empty() => unmet,
        Some(r) if !r.is_fault() && matches!(unmet, Some(crate::Unmet::Empty)) => unmet,
        _ => None,
    }
}

impl Decision<'_> {
    /// An owned copy, which outlives the machine's next run.
    pub fn owned(&self) -> OwnedDecision {
        OwnedDecision {
            choice: self.choice.to_vec(),
            accepted: self.accepted,
            reason: self.reason.cloned(),
            unmet: self.unmet,
            iterations: self.iterations,
            nested_runs: self.nested_runs,
        }
    }
}

/// An owned [`Decision`].
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct OwnedDecision {
    /// See [`Decision::choice`].
    pub choice: Vec<u32>,
    /// See [`Decision::accepted`].
    pub accepted: bool,
    /// See [`Decision::reason`].
    pub reason: Option<RejectReason>,
    /// See [`Decision::unmet`].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub unmet: Option<crate::Unmet>,
    /// See [`Decision::iterations`].
    pub iterations: u32,
    /// See [`Decision::nested_runs`].
    pub nested_runs: u32,
}

/// How to run: the seed, and the number of alternatives when the gap leaves it to the host.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Options {
    /// The seed for random tie-breaking and stochastic cues.
    pub seed: u64,
    /// The number of alternatives, for a gap whose alternatives come from the host. For a gap
    /// with named alternatives it must be `None` or equal to their number.
    pub alternatives: Option<usize>,
}

impl Options {
    /// Options with a seed.
    pub fn seed(seed: u64) -> Options {
        Options {
            seed,
            alternatives: None,
        }
    }
}

/// Runs programs. Keep one per thread and reuse it: its buffers are kept between runs.
#[derive(Debug, Default)]
pub struct Machine {
    frames: Vec<Frame>,
    reason: Option<RejectReason>,
    nested_runs: u32,
    memory: Memory,
}

/// What Take-The-Last remembers between runs: for each validated program and decision, the
/// cue order its next run starts from. Keyed by hash, so a machine that has run many programs
/// (a tournament, a soundness sweep) finds each order in constant time; `forget` empties it.
#[derive(Debug, Default)]
pub(crate) struct Memory {
    orders: HashMap<(u64, u32), Vec<u32>>,
}

impl Memory {
    pub(crate) fn order(&self, program: u64, decision: SubProgramId) -> &[u32] {
        self.orders
            .get(&(program, decision.0))
            .map_or(&[], |order| order.as_slice())
    }

    /// Moves the cues that decided to the front of the remembered order (which starts as gap
    /// order), keeping the rest in their order.
    pub(crate) fn decided(
        &mut self,
        program: u64,
        decision: SubProgramId,
        cues: usize,
        deciding: &[u32],
    ) {
        let order = self
            .orders
            .entry((program, decision.0))
            .or_insert_with(|| (0..cues as u32).collect());
        order.retain(|j| !deciding.contains(j));
        for (k, &j) in deciding.iter().enumerate() {
            order.insert(k.min(order.len()), j);
        }
    }

    /// Forgets every remembered order.
    pub(crate) fn clear(&mut self) {
        self.orders.clear();
    }
}

/// The buffers of one decision at one nesting depth.
#[derive(Debug, Default)]
struct Frame {
    alternatives: usize,
    /// For a meta-decision: its alternative `i` is the caller's cue `alt_map[i]` ...
    alt_map: Vec<u32>,
    /// ... whose validity is `meta_validity[i]` (NaN when the cue declares none).
    meta_validity: Vec<f64>,
    /// For a meta-decision: the caller's sub-program, for names in errors.
    parent: Option<SubProgramId>,
    c: Vec<u32>,
    c_prev: Vec<u32>,
    taken: Vec<u32>,
    taken_pos: Vec<u32>,
    next_unfetched: usize,
    w: Vec<u32>,
    w_prev: Vec<u32>,
    /// Where the cues the last UPDATE_CUES added start in W.
    w_fresh: usize,
    /// Whether this decision orders its cues by the last decision's (Take-The-Last).
    remembers: bool,
    used: Vec<bool>,
    m: Vec<f64>,
    e: Vec<f64>,
    /// Whether E is M (a specialised identity aggregate), so `e` is not read.
    e_is_m: bool,
    /// Whether ORDER already took the choice (fused with TAKE), so TAKE only reports it.
    taken_early: bool,
    /// Where the current iteration started, when the machine watches for repeats.
    start: Snapshot,
    e_cols: usize,
    ranks: Vec<u32>,
    weights: Vec<f64>,
    /// Cue validities (NaN for none), per cue of W or of the gap, as a step needs them.
    validities: Vec<f64>,
    /// What a host component writes, before it is checked.
    host_u32: Vec<u32>,
    host_f64: Vec<f64>,
    seen: Vec<bool>,
    scratch: Scratch,
    accepted: bool,
    /// What the last rejected choice failed, as the built-in ACCEPT found it.
    unmet: Option<crate::Unmet>,
    iterations: u32,
}

impl Frame {
    /// A' from the positions TAKE chose: the alternatives at those positions of C.
    #[inline]
    fn take_positions(&mut self) {
        self.taken.clear();
        self.taken.extend(
            self.taken_pos
                .iter()
                .filter_map(|&p| self.c.get(p as usize).copied()),
        );
    }

    fn reset(&mut self, cues: usize) {
        self.unmet = None;
        self.c.clear();
        self.c_prev.clear();
        self.taken.clear();
        self.taken_pos.clear();
        self.next_unfetched = 0;
        self.w.clear();
        self.w_prev.clear();
        self.w_fresh = 0;
        self.remembers = false;
        self.used.clear();
        self.used.resize(cues, false);
        self.m.clear();
        self.e.clear();
        self.e_is_m = false;
        self.taken_early = false;
        self.e_cols = 0;
        self.ranks.clear();
        self.accepted = false;
        self.iterations = 0;
    }
}

/// The previous working set for an UPDATE_CUES that reuses it (copied into `w_prev`, since
/// the step rewrites `w`), or nothing.
#[inline]
pub(crate) fn previous_working_set<'a>(
    w: &[u32],
    w_prev: &'a mut Vec<u32>,
    reuse: bool,
) -> &'a [u32] {
    if reuse {
        w_prev.clear();
        w_prev.extend_from_slice(w);
        w_prev
    } else {
        &[]
    }
}

/// The first iteration that watches for a repeat (see `iterate`): the first cannot come back
/// to where it started (it starts with nothing chosen), so every later one is watched, and a
/// decision accepted in its first iteration pays nothing. Shared with the ahead-of-time
/// runtime, which must reject in the same iteration.
pub(crate) const WATCH_FROM: u32 = 2;

/// What an iteration reads of the decision's state: choice set, choice, next unfetched
/// alternative, working set, used cues. (Everything else an iteration reads is fixed for the
/// run, or is the random stream.)
#[derive(Clone, Copy)]
pub(crate) struct FrameState<'a> {
    pub(crate) c: &'a [u32],
    pub(crate) taken: &'a [u32],
    pub(crate) next_unfetched: usize,
    pub(crate) w: &'a [u32],
    pub(crate) used: &'a [bool],
}

/// A frame's [`FrameState`], borrowing only the fields it names (so that the frame's
/// snapshot can be written at the same time).
macro_rules! frame_state {
    ($frame:expr) => {
        FrameState {
            c: &$frame.c,
            taken: &$frame.taken,
            next_unfetched: $frame.next_unfetched,
            w: &$frame.w,
            used: &$frame.used,
        }
    };
}

/// A copy of a [`FrameState`], the stream's position and the nested runs so far, taken when
/// an iteration starts. Its buffers are reused.
#[derive(Debug, Default)]
pub(crate) struct Snapshot {
    c: Vec<u32>,
    taken: Vec<u32>,
    next_unfetched: usize,
    w: Vec<u32>,
    used: Vec<bool>,
    rng: u64,
    pub(crate) nested_runs: u32,
}

impl Snapshot {
    pub(crate) fn save(&mut self, state: FrameState<'_>, rng: u64, nested_runs: u32) {
        self.c.clear();
        self.c.extend_from_slice(state.c);
        self.taken.clear();
        self.taken.extend_from_slice(state.taken);
        self.next_unfetched = state.next_unfetched;
        self.w.clear();
        self.w.extend_from_slice(state.w);
        self.used.clear();
        self.used.extend_from_slice(state.used);
        self.rng = rng;
        self.nested_runs = nested_runs;
    }

    /// Whether `state` and the stream are where they were when this snapshot was saved.
    pub(crate) fn is(&self, state: FrameState<'_>, rng: u64) -> bool {
        self.rng == rng
            && self.next_unfetched == state.next_unfetched
            && self.c == state.c
            && self.taken == state.taken
            && self.w == state.w
            && self.used == state.used
    }
}

/// Whether every cue of `w` gives the same values when asked again: meta cues (computed by
/// the machine) and host cues that say they are [`Cue::repeatable`].
fn repeatable_cues(sub: &SubProgram, w: &[u32], cues: &mut Host<'_, '_>) -> bool {
    w.iter().all(|&j| {
        let meta = sub
            .gap
            .cues
            .get(j as usize)
            .is_some_and(|c| c.meta.is_some());
        meta || cues.cue(j as usize).is_some_and(|c| c.repeatable())
    })
}

fn malformed(message: &str) -> RejectReason {
    RejectReason::Malformed {
        message: message.to_owned(),
    }
}

impl Machine {
    /// A machine with empty buffers.
    pub fn new() -> Machine {
        Machine::default()
    }

    /// Forgets every cue order Take-The-Last remembered, so the next run of each decision
    /// starts from gap order again.
    pub fn forget(&mut self) {
        self.memory.clear();
    }

    /// Runs `program` with `seed`. `cues` are the host's cues in the order `binding` (from
    /// [`ValidProgram::bind`]) named them.
    pub fn run(
        &mut self,
        program: &ValidProgram,
        binding: &Binding,
        cues: &mut [&mut dyn Cue],
        seed: u64,
    ) -> Decision<'_> {
        self.run_with(program, binding, Options::seed(seed), cues, &mut NoObserver)
    }

    /// Runs `program` with options and an observer that sees every step.
    pub fn run_with<O: Observer>(
        &mut self,
        program: &ValidProgram,
        binding: &Binding,
        options: Options,
        cues: &mut [&mut dyn Cue],
        observer: &mut O,
    ) -> Decision<'_> {
        let needed = (program.max_depth as usize).min(program.subprograms.len()) + 1;
        if self.frames.len() < needed {
            self.frames.resize_with(needed, Frame::default);
        }
        let prepared = if !binding.fits(program) {
            Err(malformed(
                "the cues were bound to another program; bind them to this one",
            ))
        } else if cues.len() != binding.len() {
            Err(RejectReason::Malformed {
                message: format!(
                    "{} cues were passed, but the binding names {}",
                    cues.len(),
                    binding.len()
                ),
            })
        } else {
            self.prepare_entry(program, options)
        };
        let mut run = Run {
            program,
            rng: Rng::new(options.seed),
            observer,
            nested_runs: 0,
            memory: &mut self.memory,
        };
        let mut host = Host {
            binding: Some(binding),
            cues,
        };
        let result = match prepared {
            Ok(()) => run_decision(&mut run, program.entry, 0, &mut self.frames, &mut host),
            Err(reason) => {
                if let Some(frame) = self.frames.first_mut() {
                    frame.reset(0);
                }
                Err(reason)
            }
        };
        self.nested_runs = run.nested_runs;
        self.reason = result.err();
        let (choice, iterations, unmet) = self.frames.first().map_or((&[][..], 0, None), |f| {
            (f.taken.as_slice(), f.iterations, f.unmet)
        });
        Decision {
            choice,
            accepted: self.reason.is_none(),
            reason: self.reason.as_ref(),
            unmet: unmet_of(self.reason.as_ref(), choice, unmet),
            iterations,
            nested_runs: self.nested_runs,
        }
    }

    fn prepare_entry(&mut self, program: &Program, options: Options) -> Result<(), RejectReason> {
        let entry = program
            .subprograms
            .get(program.entry.index())
            .ok_or_else(|| malformed("the program's entry does not exist"))?;
        let named = match &entry.gap.alternatives {
            AlternativesSpec::Named(names) => Some(names.len()),
            AlternativesSpec::Host => None,
            AlternativesSpec::ParentCues => {
                return Err(malformed(
                    "a meta-decision cannot be run on its own; it runs inside take_the_best",
                ));
            }
        };
        let alternatives = entry_alternatives(named, options.alternatives)?;
        let frame = self
            .frames
            .first_mut()
            .ok_or_else(|| malformed("no frame"))?;
        frame.alternatives = alternatives;
        frame.parent = None;
        frame.alt_map.clear();
        frame.meta_validity.clear();
        Ok(())
    }
}

/// The number of alternatives of an entry gap that names `named` (`None`: the host gives
/// them) when the host says `given`.
pub(crate) fn entry_alternatives(
    named: Option<usize>,
    given: Option<usize>,
) -> Result<usize, RejectReason> {
    match (named, given) {
        (Some(n), None) => Ok(n),
        (Some(n), Some(m)) if n == m => Ok(n),
        (Some(n), Some(m)) => Err(RejectReason::Malformed {
            message: format!("the gap names {n} alternatives, but the problem has {m}"),
        }),
        (None, Some(m)) => Ok(m),
        (None, None) => Err(malformed(
            "the gap takes its alternatives from the host; pass their number in Options",
        )),
    }
}

/// What one run shares across its decisions and meta-decisions.
struct Run<'r, O> {
    program: &'r ValidProgram,
    rng: Rng,
    observer: &'r mut O,
    nested_runs: u32,
    memory: &'r mut Memory,
}

/// The host's cues as a run finds them: through the binding. A meta-decision has none (it
/// reads only meta cues, which the machine computes).
struct Host<'a, 'c> {
    binding: Option<&'a Binding>,
    cues: &'a mut [&'c mut dyn Cue],
}

impl Host<'_, '_> {
    /// The host's cue for cue `j` of the gap.
    fn cue(&mut self, j: usize) -> Option<&mut dyn Cue> {
        let position = self.binding?.host(j)?;
        let cue = self.cues.get_mut(position)?;
        Some(&mut **cue)
    }
}

/// Runs one decision in `frames[0]`; deeper frames serve its meta-decisions.
fn run_decision<O: Observer>(
    run: &mut Run<'_, O>,
    id: SubProgramId,
    depth: u32,
    frames: &mut [Frame],
    cues: &mut Host<'_, '_>,
) -> Result<(), RejectReason> {
    let program = run.program;
    let Some(sub) = program.subprograms.get(id.index()) else {
        return Err(malformed("a sub-program does not exist"));
    };
    let Some((frame, deeper)) = frames.split_first_mut() else {
        return Err(RejectReason::NestingTooDeep);
    };
    frame.reset(sub.gap.cues.len());
    run.observer.event(Event::Start {
        depth,
        decision: &sub.name,
    });
    let result = iterate(run, id, sub, depth, frame, deeper, cues);
    match &result {
        Ok(()) if frame.remembers => {
            // `w_fresh` counts the kept part of W, which W starts with.
            let deciding = &frame.w[frame.w_fresh..];
            run.memory
                .decided(program.id(), id, sub.gap.cues.len(), deciding);
        }
        Ok(()) => {}
        Err(reason) if reason.is_fault() || reason.leaves_no_choice() => frame.taken.clear(),
        Err(_) => {}
    }
    run.observer.event(Event::Finish {
        depth,
        accepted: result.is_ok(),
        reason: result.as_ref().err(),
        iterations: frame.iterations,
    });
    result
}

impl RejectReason {
    /// Whether the reason is a fault of a cue, a host component or the program (rather than a
    /// decision that found nothing acceptable).
    pub(crate) fn is_fault(&self) -> bool {
        matches!(
            self,
            RejectReason::CueFailed { .. }
                | RejectReason::ComponentFailed { .. }
                | RejectReason::GuaranteeBroken { .. }
                | RejectReason::Malformed { .. }
        )
    }

    /// Whether the decision stopped before it had a choice to report. Running out of
    /// alternatives or cues after a rejected iteration keeps that iteration's choice: it is
    /// the last choice made, and what the decision failed is said about it.
    pub(crate) fn leaves_no_choice(&self) -> bool {
        matches!(self, RejectReason::NestingTooDeep)
    }
}

fn iterate<O: Observer>(
    run: &mut Run<'_, O>,
    id: SubProgramId,
    sub: &SubProgram,
    depth: u32,
    frame: &mut Frame,
    deeper: &mut [Frame],
    cues: &mut Host<'_, '_>,
) -> Result<(), RejectReason> {
    let program = run.program;
    let specialised = program.plan().specialised;
    let repeats = program.plan().repeatable;
    let plan = program.plan().sub(id.index());
    let validity_order = plan.validity_order.as_slice();
    // ORDER and TAKE in one, for an observer that reads no ranks.
    let fused = if specialised && !run.observer.wants_ranks() {
        plan.fused_take
    } else {
        None
    };
    loop {
        if frame.iterations >= sub.max_iterations {
            return Err(RejectReason::IterationLimit);
        }
        frame.iterations += 1;
        run.observer.event(Event::Iteration {
            depth,
            iteration: frame.iterations,
        });
        // From the second iteration on, remember where this one starts, to see whether it
        // comes back there.
        let watching = repeats && frame.iterations >= WATCH_FROM;
        if watching {
            frame
                .start
                .save(frame_state!(frame), run.rng.position(), run.nested_runs);
        }
        let mut at = sub.start;
        // A valid program reaches ACCEPT within seven steps; the bound keeps a malformed one
        // from looping without counting iterations.
        let mut steps = 0usize;
        loop {
            steps += 1;
            if steps > sub.states.len() + 1 {
                return Err(malformed("the states do not reach ACCEPT"));
            }
            let Some(state) = sub.states.get(at.index()) else {
                return Err(malformed("a state does not exist"));
            };
            let n = frame.c.len();
            match state.step {
                // Take-the-best's cue order without a meta-decision (the tournament's most
                // common fetch), from the order worked out at validation.
                Step::UpdateCues(UpdateCues::FetchOrdered {
                    order: CueOrder::Validity,
                    reuse,
                    iter_add,
                }) if specialised => {
                    let prev = previous_working_set(&frame.w, &mut frame.w_prev, reuse);
                    frame.w_fresh = prev.len();
                    components::fetch_in_order(
                        validity_order.iter().copied(),
                        reuse,
                        iter_add.get(),
                        prev,
                        &mut frame.used,
                        &mut frame.w,
                    );
                    run.observer.event(Event::Cues {
                        depth,
                        working_set: &frame.w,
                    });
                }
                // The literature library's steps and host steps run out of line, so that the
                // paper's steps compile to the loop they had before.
                step @ (Step::UpdateAlternatives(UpdateAlternatives::KeepUntaken { .. })
                | Step::UpdateCues(UpdateCues::FetchOrdered { .. })
                | Step::Aggregate(Aggregate::Franklin | Aggregate::LogOdds)
                | Step::Take(
                    Take::EliminateByAspects | Take::KBest { .. } | Take::Screen(_),
                )
                | Step::Host(_)) => extended_step(run, id, sub, depth, frame, step)?,
                // `keep all` with every alternative fetched and room for the whole choice set
                // leaves C as it is: nothing to copy or rebuild.
                Step::UpdateAlternatives(UpdateAlternatives::Keep {
                    policy: KeepPolicy::All,
                    capacity,
                }) if specialised
                    && frame.next_unfetched >= frame.alternatives
                    && capacity.get() >= frame.c.len() =>
                {
                    run.observer.event(Event::Alternatives {
                        depth,
                        choice_set: &frame.c,
                    });
                }
                Step::UpdateAlternatives(UpdateAlternatives::Keep { policy, capacity }) => {
                    // Only `keep all` reads the previous choice set. It is copied rather than
                    // swapped: swapping would leave one buffer without capacity after an odd
                    // number of iterations, and the next run would grow it again.
                    let prev: &[u32] = if policy == KeepPolicy::All {
                        frame.c_prev.clear();
                        frame.c_prev.extend_from_slice(&frame.c);
                        &frame.c_prev
                    } else {
                        &[]
                    };
                    components::keep(
                        policy,
                        capacity.get(),
                        prev,
                        &frame.taken,
                        &mut frame.next_unfetched,
                        frame.alternatives,
                        &mut frame.c,
                    );
                    run.observer.event(Event::Alternatives {
                        depth,
                        choice_set: &frame.c,
                    });
                }
                Step::UpdateCues(UpdateCues::Fetch { reuse, iter_add }) => {
                    let prev = previous_working_set(&frame.w, &mut frame.w_prev, reuse);
                    frame.w_fresh = prev.len();
                    components::fetch(reuse, iter_add.get(), prev, &mut frame.used, &mut frame.w);
                    run.observer.event(Event::Cues {
                        depth,
                        working_set: &frame.w,
                    });
                }
                Step::UpdateCues(UpdateCues::TakeTheBest { decision }) => {
                    take_the_best(run, id, sub, depth, frame, deeper, decision)?;
                }
                Step::Assess(_) => {
                    assess(program, sub, frame, &mut run.rng, cues)?;
                    run.observer.event(Event::Assessed {
                        depth,
                        rows: n,
                        matrix: &frame.m,
                    });
                }
                Step::Aggregate(Aggregate::Identity) if specialised => {
                    // E is M: the steps after read M where they would read a copy.
                    frame.e_is_m = true;
                    frame.e_cols = frame.m.len().checked_div(n).unwrap_or(0);
                    run.observer.event(Event::Aggregated {
                        depth,
                        rows: n,
                        matrix: &frame.m,
                    });
                }
                Step::Aggregate(agg) => {
                    frame.e_is_m = false;
                    frame.e_cols = components::aggregate(
                        agg,
                        &frame.m,
                        n,
                        &frame.weights,
                        &mut frame.e,
                        &mut frame.scratch,
                    );
                    run.observer.event(Event::Aggregated {
                        depth,
                        rows: n,
                        matrix: &frame.e,
                    });
                }
                Step::Order(order) if fused.is_some() && frame.e_cols == 1 => {
                    // TAKE straight from the values: no ranks (the observer reads none).
                    let e = if frame.e_is_m { &frame.m } else { &frame.e };
                    if let Some(take) = fused {
                        special::take_by_value(
                            order,
                            take,
                            &e[..n],
                            &mut run.rng,
                            &mut frame.taken_pos,
                        );
                    }
                    frame.ranks.clear();
                    frame.taken_early = true;
                    run.observer.event(Event::Ordered {
                        depth,
                        ranks: &frame.ranks,
                    });
                }
                Step::Order(order) => {
                    let e = if frame.e_is_m { &frame.m } else { &frame.e };
                    if !(specialised
                        && special::order_pair(order, e, n, frame.e_cols, &mut frame.ranks))
                    {
                        components::order(
                            order,
                            e,
                            n,
                            frame.e_cols,
                            &mut frame.ranks,
                            &mut frame.scratch,
                        );
                    }
                    run.observer.event(Event::Ordered {
                        depth,
                        ranks: &frame.ranks,
                    });
                }
                Step::Take(_) if frame.taken_early => {
                    frame.taken_early = false;
                    frame.take_positions();
                    run.observer.event(Event::Taken {
                        depth,
                        choice: &frame.taken,
                    });
                }
                Step::Take(take) => {
                    components::take(
                        take,
                        &frame.ranks,
                        &mut run.rng,
                        &mut frame.taken_pos,
                        &mut frame.scratch,
                    );
                    frame.take_positions();
                    run.observer.event(Event::Taken {
                        depth,
                        choice: &frame.taken,
                    });
                }
                Step::Accept(accept) => {
                    frame.accepted = components::accept(
                        accept,
                        &frame.taken_pos,
                        &frame.m,
                        n,
                        &frame.w,
                        &sub.gap.quality,
                    );
                    frame.unmet = if frame.accepted {
                        None
                    } else {
                        components::unmet(
                            accept,
                            &frame.taken_pos,
                            &frame.c,
                            &frame.m,
                            &frame.w,
                            &sub.gap.quality,
                        )
                    };
                    run.observer.event(Event::Accept {
                        depth,
                        accepted: frame.accepted,
                    });
                }
            }
            match state.next {
                Transition::Continue(next) => at = next,
                Transition::ContinueUnlessEmpty { next, reason } => {
                    let empty = match reason {
                        EmptyReason::NoAlternatives => frame.c.is_empty(),
                        EmptyReason::NoCues => frame.w.is_empty(),
                    };
                    if empty {
                        return Err(reason.into());
                    }
                    at = next;
                }
                Transition::AcceptOrLoop { .. } if frame.accepted => return Ok(()),
                Transition::AcceptOrLoop { .. } => {
                    // (An iteration that ran a nested decision is not skipped: its count
                    // is part of the decision, and the shipped meta-decision draws anyway.)
                    if watching
                        && run.nested_runs == frame.start.nested_runs
                        && frame.start.is(frame_state!(frame), run.rng.position())
                        && repeatable_cues(sub, &frame.w, cues)
                    {
                        // Every later iteration would repeat this one.
                        return Err(RejectReason::Repeats);
                    }
                    break;
                }
            }
        }
    }
}

/// The steps of the literature library and host steps, out of line (see `iterate`).
#[inline(never)]
fn extended_step<O: Observer>(
    run: &mut Run<'_, O>,
    id: SubProgramId,
    sub: &SubProgram,
    depth: u32,
    frame: &mut Frame,
    step: Step,
) -> Result<(), RejectReason> {
    let program = run.program;
    let n = frame.c.len();
    match step {
        Step::UpdateAlternatives(UpdateAlternatives::KeepUntaken { capacity }) => {
            frame.c_prev.clear();
            frame.c_prev.extend_from_slice(&frame.c);
            components::keep_untaken(
                capacity.get(),
                &frame.c_prev,
                &frame.taken,
                &mut frame.next_unfetched,
                frame.alternatives,
                &mut frame.c,
                &mut frame.scratch,
            );
            run.observer.event(Event::Alternatives {
                depth,
                choice_set: &frame.c,
            });
        }
        Step::UpdateCues(UpdateCues::FetchOrdered {
            order,
            reuse,
            iter_add,
        }) => {
            let prev = previous_working_set(&frame.w, &mut frame.w_prev, reuse);
            frame.w_fresh = prev.len();
            frame.validities.clear();
            if order == CueOrder::Validity {
                frame
                    .validities
                    .extend(sub.gap.cues.iter().map(|c| c.validity.unwrap_or(f64::NAN)));
            }
            let memory = if order == CueOrder::Last {
                frame.remembers = true;
                run.memory.order(program.id(), id)
            } else {
                &[]
            };
            components::fetch_ordered(
                order,
                reuse,
                iter_add.get(),
                prev,
                &mut frame.used,
                &frame.validities,
                memory,
                &mut run.rng,
                &mut frame.w,
                &mut frame.scratch,
            );
            run.observer.event(Event::Cues {
                depth,
                working_set: &frame.w,
            });
        }
        // Franklin's rule and log-odds weigh by the cues' validities.
        Step::Aggregate(agg @ (Aggregate::Franklin | Aggregate::LogOdds)) => {
            frame.validities.clear();
            frame.validities.extend(frame.w.iter().map(|&j| {
                sub.gap
                    .cues
                    .get(j as usize)
                    .and_then(|c| c.validity)
                    .unwrap_or(f64::NAN)
            }));
            frame.e_cols = components::aggregate(
                agg,
                &frame.m,
                n,
                &frame.validities,
                &mut frame.e,
                &mut frame.scratch,
            );
            frame.e_is_m = false;
            run.observer.event(Event::Aggregated {
                depth,
                rows: n,
                matrix: &frame.e,
            });
        }
        Step::Take(Take::EliminateByAspects) => {
            // Elimination by aspects reads M rather than the ranks.
            components::eliminate_by_aspects(
                &frame.m,
                n,
                &frame.weights,
                &mut run.rng,
                &mut frame.taken_pos,
            );
            frame.take_positions();
            run.observer.event(Event::Taken {
                depth,
                choice: &frame.taken,
            });
        }
        // The k best and the screens read M and the thresholds as well as the ranks.
        Step::Take(take @ (Take::KBest { .. } | Take::Screen(_))) => {
            match take {
                Take::KBest {
                    k,
                    screen,
                    random_ties,
                } => components::k_best(
                    k,
                    screen,
                    random_ties,
                    &frame.ranks,
                    &frame.m,
                    n,
                    &frame.w,
                    &sub.gap.quality,
                    &mut run.rng,
                    &mut frame.taken_pos,
                    &mut frame.scratch,
                ),
                Take::Screen(screen) => components::screen(
                    screen,
                    &frame.m,
                    n,
                    &frame.w,
                    &sub.gap.quality,
                    &mut frame.taken_pos,
                ),
                _ => {}
            }
            frame.take_positions();
            run.observer.event(Event::Taken {
                depth,
                choice: &frame.taken,
            });
        }
        Step::Host(step) => host_step(run, sub, depth, frame, step)?,
        // The paper's steps run in `iterate`.
        _ => return Err(malformed("a step ran out of line that runs in line")),
    }
    Ok(())
}

/// `take_the_best`'s alternatives: the caller's cues not `used` yet (into `alt_map`), with
/// their validities (NaN for none).
#[inline(always)]
pub(crate) fn unused_cues(
    used: &[bool],
    validity: impl Fn(usize) -> f64,
    alt_map: &mut Vec<u32>,
    meta_validity: &mut Vec<f64>,
) {
    alt_map.clear();
    meta_validity.clear();
    for (j, used) in used.iter().enumerate() {
        if !used {
            alt_map.push(j as u32);
            meta_validity.push(validity(j));
        }
    }
}

/// `take_the_best`'s choice (alternatives of the meta-decision, which are the caller's cues
/// `alt_map`) appended to the caller's working set `w`, each marked used. (Generated code
/// calls it; the machine's `take_the_best` writes the same loop in place.)
#[inline(always)]
pub(crate) fn chosen_cues(taken: &[u32], alt_map: &[u32], w: &mut Vec<u32>, used: &mut [bool]) {
    for &a in taken {
        if let Some(&cue) = alt_map.get(a as usize) {
            w.push(cue);
            if let Some(flag) = used.get_mut(cue as usize) {
                *flag = true;
            }
        }
    }
}

/// UPDATE_CUES (`take_the_best`): runs the meta-decision over the unused cues in the next
/// frame and takes its choice as W.
fn take_the_best<O: Observer>(
    run: &mut Run<'_, O>,
    id: SubProgramId,
    sub: &SubProgram,
    depth: u32,
    frame: &mut Frame,
    deeper: &mut [Frame],
    decision: SubProgramId,
) -> Result<(), RejectReason> {
    frame.w.clear();
    frame.w_fresh = 0;
    if depth >= run.program.max_depth {
        return Err(RejectReason::NestingTooDeep);
    }
    let Some(child) = deeper.first_mut() else {
        return Err(RejectReason::NestingTooDeep);
    };
    unused_cues(
        &frame.used,
        |j| {
            let validity = sub.gap.cues.get(j).and_then(|c| c.validity);
            validity.unwrap_or(f64::NAN)
        },
        &mut child.alt_map,
        &mut child.meta_validity,
    );
    child.alternatives = child.alt_map.len();
    child.parent = Some(id);
    run.nested_runs += 1;
    let mut no_cues = Host {
        binding: None,
        cues: &mut [],
    };
    let result = run_decision(run, decision, depth + 1, deeper, &mut no_cues);
    match result {
        Ok(()) => {
            if let Some(child) = deeper.first() {
                // `chosen_cues`, written in place: calling it here cost Decide-On-Room 2.5%
                // more instructions (6474 -> 6640 per decision, callgrind).
                for &a in &child.taken {
                    if let Some(&cue) = child.alt_map.get(a as usize) {
                        frame.w.push(cue);
                        if let Some(flag) = frame.used.get_mut(cue as usize) {
                            *flag = true;
                        }
                    }
                }
            }
        }
        // A fault is worth reporting; any other rejection of the meta-decision just leaves
        // no cues.
        Err(reason) if reason.is_fault() => return Err(reason),
        Err(_) => {}
    }
    run.observer.event(Event::Cues {
        depth,
        working_set: &frame.w,
    });
    Ok(())
}

/// A host component's step: calls the implementation, checks what it wrote, and moves it
/// where the built-in step of its slot would have put it.
fn host_step<O: Observer>(
    run: &mut Run<'_, O>,
    sub: &SubProgram,
    depth: u32,
    frame: &mut Frame,
    step: HostStep,
) -> Result<(), RejectReason> {
    let program = run.program;
    let (Some(spec), Some(component)) = (
        program.components.get(step.index as usize),
        program.component(step.index),
    ) else {
        return Err(malformed("a host step names no registered component"));
    };
    let failed = |e: crate::ComponentError| RejectReason::ComponentFailed {
        component: spec.id.clone(),
        message: e.message,
    };
    let broken = |message: String| RejectReason::GuaranteeBroken {
        component: spec.id.clone(),
        message,
    };
    let n = frame.c.len();
    let slot = step.slot.index();
    let inputs = Inputs {
        gap: &sub.gap,
        params: Params(&spec.params),
        iteration: frame.iterations,
        alternatives: frame.alternatives,
        choice_set: &frame.c,
        working_set: &frame.w,
        used: &frame.used,
        matrix: if slot > 2 { &frame.m } else { &[] },
        evaluation: match slot {
            4.. if frame.e_is_m => &frame.m,
            4.. => &frame.e,
            _ => &[],
        },
        evaluation_columns: if slot > 3 { frame.e_cols } else { 0 },
        ranks: if slot > 4 { &frame.ranks } else { &[] },
        choice: match slot {
            0 => &frame.taken,
            6 => &frame.taken_pos,
            _ => &[],
        },
    };
    match component {
        Component::UpdateAlternatives(c) => {
            frame.host_u32.clear();
            c.update_alternatives(&inputs, &mut run.rng, &mut frame.host_u32)
                .map_err(failed)?;
            distinct_below(
                &frame.host_u32,
                frame.alternatives,
                "alternatives",
                &mut frame.seen,
            )
            .map_err(|m| broken(format!("its choice set {m}")))?;
            std::mem::swap(&mut frame.c, &mut frame.host_u32);
            run.observer.event(Event::Alternatives {
                depth,
                choice_set: &frame.c,
            });
        }
        Component::UpdateCues(c) => {
            frame.host_u32.clear();
            c.update_cues(&inputs, &mut run.rng, &mut frame.host_u32)
                .map_err(failed)?;
            distinct_below(&frame.host_u32, sub.gap.cues.len(), "cues", &mut frame.seen)
                .map_err(|m| broken(format!("its working set {m}")))?;
            // The cues it adds are the ones the previous working set did not hold.
            frame.w_fresh = frame
                .host_u32
                .iter()
                .take_while(|j| frame.w.contains(j))
                .count();
            std::mem::swap(&mut frame.w, &mut frame.host_u32);
            for &j in &frame.w {
                if let Some(flag) = frame.used.get_mut(j as usize) {
                    *flag = true;
                }
            }
            run.observer.event(Event::Cues {
                depth,
                working_set: &frame.w,
            });
        }
        Component::Aggregate(c) => {
            frame.host_f64.clear();
            let cols = c
                .aggregate(&inputs, &mut run.rng, &mut frame.host_f64)
                .map_err(failed)?;
            let expected = n.checked_mul(cols);
            if cols == 0 && n > 0 {
                return Err(broken("it returned an evaluation with no columns".into()));
            }
            if expected != Some(frame.host_f64.len()) {
                return Err(broken(format!(
                    "it wrote {} values for {cols} columns of {n} alternatives",
                    frame.host_f64.len()
                )));
            }
            if let Some(v) = frame.host_f64.iter().find(|v| !v.is_finite()) {
                return Err(broken(format!("it wrote the non-finite value {v}")));
            }
            std::mem::swap(&mut frame.e, &mut frame.host_f64);
            frame.e_is_m = false;
            frame.e_cols = cols;
            run.observer.event(Event::Aggregated {
                depth,
                rows: n,
                matrix: &frame.e,
            });
        }
        Component::Order(c) => {
            frame.host_u32.clear();
            c.order(&inputs, &mut run.rng, &mut frame.host_u32)
                .map_err(failed)?;
            if frame.host_u32.len() != n {
                return Err(broken(format!(
                    "it wrote {} ranks for {n} alternatives",
                    frame.host_u32.len()
                )));
            }
            if let Some(r) = frame.host_u32.iter().find(|r| **r as usize >= n) {
                return Err(broken(format!(
                    "it wrote rank {r}, but ranks of {n} alternatives are below {n}"
                )));
            }
            std::mem::swap(&mut frame.ranks, &mut frame.host_u32);
            run.observer.event(Event::Ordered {
                depth,
                ranks: &frame.ranks,
            });
        }
        Component::Take(c) => {
            frame.host_u32.clear();
            c.take(&inputs, &mut run.rng, &mut frame.host_u32)
                .map_err(failed)?;
            if let Some(w) = frame.host_u32.windows(2).find(|w| w[0] >= w[1]) {
                return Err(broken(format!(
                    "its choice is not in choice-set order without repeats ({} then {})",
                    w[0], w[1]
                )));
            }
            if let Some(p) = frame.host_u32.iter().find(|p| **p as usize >= n) {
                return Err(broken(format!(
                    "it took position {p} of a choice set of {n}"
                )));
            }
            check_size(spec, frame.host_u32.len()).map_err(broken)?;
            std::mem::swap(&mut frame.taken_pos, &mut frame.host_u32);
            frame.take_positions();
            run.observer.event(Event::Taken {
                depth,
                choice: &frame.taken,
            });
        }
        Component::Accept(c) => {
            let accepted = c.accept(&inputs).map_err(failed)?;
            if accepted {
                check_size(spec, frame.taken_pos.len()).map_err(broken)?;
                let meets = components::accept(
                    Accept::Satisficing,
                    &frame.taken_pos,
                    &frame.m,
                    n,
                    &frame.w,
                    &sub.gap.quality,
                );
                if spec.enforces_quality && !meets {
                    return Err(broken(
                        "it accepted a choice that does not meet the gap's quality thresholds"
                            .into(),
                    ));
                }
            }
            frame.accepted = accepted;
            // Only the built-in ACCEPTs say what a choice failed.
            frame.unmet = None;
            run.observer.event(Event::Accept {
                depth,
                accepted: frame.accepted,
            });
        }
    }
    Ok(())
}

/// Whether every value is below `bound` and none repeats; otherwise what is wrong, in words
/// that follow "its choice set" (`what` names the things counted).
fn distinct_below(
    values: &[u32],
    bound: usize,
    what: &str,
    seen: &mut Vec<bool>,
) -> Result<(), String> {
    seen.clear();
    seen.resize(bound, false);
    for &v in values {
        match seen.get_mut(v as usize) {
            None => return Err(format!("holds {v}, but there are only {bound} {what}")),
            Some(true) => return Err(format!("holds {v} twice")),
            Some(flag) => *flag = true,
        }
    }
    Ok(())
}

/// Whether a choice of `size` is one the component's size guarantees allow.
fn check_size(spec: &HostSpec, size: usize) -> Result<(), String> {
    match spec.sizes {
        Some(sizes) if !sizes.contains(size) => Err(format!(
            "its choice has {size} alternatives, which its size guarantee does not allow"
        )),
        _ => Ok(()),
    }
}

/// ASSESS (`all_cues`): evaluates every cue of W on the whole of C into M, checking answers.
fn assess(
    program: &Program,
    sub: &SubProgram,
    frame: &mut Frame,
    rng: &mut Rng,
    cues: &mut Host<'_, '_>,
) -> Result<(), RejectReason> {
    frame.m.clear();
    frame.weights.clear();
    for &j in &frame.w {
        let Some(spec) = sub.gap.cues.get(j as usize) else {
            return Err(malformed("a cue index is out of range"));
        };
        let evaluated = match spec.meta {
            Some(MetaCueKind::Validity) => {
                for &a in &frame.c {
                    let v = frame
                        .meta_validity
                        .get(a as usize)
                        .copied()
                        .unwrap_or(f64::NAN);
                    if v.is_nan() {
                        let parent_cue = frame
                            .parent
                            .and_then(|p| program.subprograms.get(p.index()))
                            .and_then(|p| {
                                let cue = frame.alt_map.get(a as usize)?;
                                p.gap.cues.get(*cue as usize)
                            })
                            .map_or("?", |c| c.name.as_str());
                        return Err(RejectReason::CueFailed {
                            cue: spec.name.clone(),
                            message: format!("cue `{parent_cue}` declares no validity"),
                        });
                    }
                    frame.m.push(v);
                }
                Ok(())
            }
            None => match cues.cue(j as usize) {
                Some(cue) => components::assess_column(cue, &frame.c, rng, &mut frame.m),
                None => Err(CueError::new("no implementation was supplied for this cue")),
            },
        };
        // Meta cues' values are validities, finite (`validate`) and checked for NaN as they
        // are read; host cues' answers are checked by `assess_column`.
        if let Err(e) = evaluated {
            return Err(RejectReason::CueFailed {
                cue: spec.name.clone(),
                message: e.message,
            });
        }
        frame.weights.push(spec.weight);
    }
    Ok(())
}

impl From<EmptyReason> for RejectReason {
    fn from(reason: EmptyReason) -> RejectReason {
        match reason {
            EmptyReason::NoAlternatives => RejectReason::NoAlternatives,
            EmptyReason::NoCues => RejectReason::NoCues,
        }
    }
}

//! The machine: runs a [`Program`] on a problem, with a seed the caller controls.
//!
//! A [`Machine`] owns every buffer a run needs (choice sets, working sets, matrices, ranks,
//! scratch), one frame per nesting depth, and reuses them across runs, so once it has run a
//! decision of a given size it runs it again without allocating. Each iteration walks the
//! sub-program's states, dispatching each step with a `match`; `take_the_best` runs its
//! meta-decision in the next frame. Runs are deterministic: the same program, cues and seed
//! give the same decision and the same trace.

use crate::RejectReason;
use crate::components::{self, Scratch};
use crate::cue::{Cue, CueError};
use crate::observe::{Event, NoObserver, Observer};
use crate::program::{
    AlternativesSpec, EmptyReason, KeepPolicy, MetaCueKind, Program, Step, SubProgram,
    SubProgramId, Transition, UpdateAlternatives, UpdateCues,
};
use crate::rng::Rng;
use crate::valid::{Binding, ValidProgram};

/// The outcome of a run, borrowing the machine's buffers.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Decision<'m> {
    /// The choice A', as indices into the entry gap's alternatives, in choice-set order.
    /// Empty when the decision was rejected for want of alternatives or cues, or a cue failed;
    /// the last choice when the iteration limit was reached.
    pub choice: &'m [u32],
    /// Whether the choice was accepted.
    pub accepted: bool,
    /// Why the decision was rejected.
    pub reason: Option<&'m RejectReason>,
    /// Iterations of the entry decision.
    pub iterations: u32,
    /// How many nested (meta-)decisions ran.
    pub nested_runs: u32,
}

impl Decision<'_> {
    /// An owned copy, which outlives the machine's next run.
    pub fn owned(&self) -> OwnedDecision {
        OwnedDecision {
            choice: self.choice.to_vec(),
            accepted: self.accepted,
            reason: self.reason.cloned(),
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
    used: Vec<bool>,
    m: Vec<f64>,
    e: Vec<f64>,
    e_cols: usize,
    ranks: Vec<u32>,
    weights: Vec<f64>,
    scratch: Scratch,
    accepted: bool,
    iterations: u32,
}

impl Frame {
    fn reset(&mut self, cues: usize) {
        self.c.clear();
        self.c_prev.clear();
        self.taken.clear();
        self.taken_pos.clear();
        self.next_unfetched = 0;
        self.w.clear();
        self.w_prev.clear();
        self.used.clear();
        self.used.resize(cues, false);
        self.m.clear();
        self.e.clear();
        self.e_cols = 0;
        self.ranks.clear();
        self.accepted = false;
        self.iterations = 0;
    }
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
        let mut rng = Rng::new(options.seed);
        self.nested_runs = 0;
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
        let mut host = Host {
            binding: Some(binding),
            cues,
        };
        let result = match prepared {
            Ok(()) => run_decision(
                program,
                program.entry,
                0,
                &mut self.frames,
                &mut rng,
                &mut host,
                observer,
                &mut self.nested_runs,
            ),
            Err(reason) => {
                if let Some(frame) = self.frames.first_mut() {
                    frame.reset(0);
                }
                Err(reason)
            }
        };
        self.reason = result.err();
        let (choice, iterations) = self
            .frames
            .first()
            .map_or((&[][..], 0), |f| (f.taken.as_slice(), f.iterations));
        Decision {
            choice,
            accepted: self.reason.is_none(),
            reason: self.reason.as_ref(),
            iterations,
            nested_runs: self.nested_runs,
        }
    }

    fn prepare_entry(&mut self, program: &Program, options: Options) -> Result<(), RejectReason> {
        let entry = program
            .subprograms
            .get(program.entry.index())
            .ok_or_else(|| malformed("the program's entry does not exist"))?;
        let alternatives = match (&entry.gap.alternatives, options.alternatives) {
            (AlternativesSpec::Named(names), None) => names.len(),
            (AlternativesSpec::Named(names), Some(n)) if n == names.len() => n,
            (AlternativesSpec::Named(names), Some(n)) => {
                return Err(RejectReason::Malformed {
                    message: format!(
                        "the gap names {} alternatives, but the problem has {n}",
                        names.len()
                    ),
                });
            }
            (AlternativesSpec::Host, Some(n)) => n,
            (AlternativesSpec::Host, None) => {
                return Err(malformed(
                    "the gap takes its alternatives from the host; pass their number in Options",
                ));
            }
            (AlternativesSpec::ParentCues, _) => {
                return Err(malformed(
                    "a meta-decision cannot be run on its own; it runs inside take_the_best",
                ));
            }
        };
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
#[allow(clippy::too_many_arguments)]
fn run_decision<O: Observer>(
    program: &Program,
    id: SubProgramId,
    depth: u32,
    frames: &mut [Frame],
    rng: &mut Rng,
    cues: &mut Host<'_, '_>,
    observer: &mut O,
    nested_runs: &mut u32,
) -> Result<(), RejectReason> {
    let Some(sub) = program.subprograms.get(id.index()) else {
        return Err(malformed("a sub-program does not exist"));
    };
    let Some((frame, deeper)) = frames.split_first_mut() else {
        return Err(RejectReason::NestingTooDeep);
    };
    frame.reset(sub.gap.cues.len());
    observer.event(Event::Start {
        depth,
        decision: &sub.name,
    });
    let result = iterate(
        program,
        id,
        sub,
        depth,
        frame,
        deeper,
        rng,
        cues,
        observer,
        nested_runs,
    );
    if matches!(
        result,
        Err(RejectReason::NoAlternatives
            | RejectReason::NoCues
            | RejectReason::CueFailed { .. }
            | RejectReason::Malformed { .. }
            | RejectReason::NestingTooDeep)
    ) {
        frame.taken.clear();
    }
    observer.event(Event::Finish {
        depth,
        accepted: result.is_ok(),
        reason: result.as_ref().err(),
        iterations: frame.iterations,
    });
    result
}

#[allow(clippy::too_many_arguments)]
fn iterate<O: Observer>(
    program: &Program,
    id: SubProgramId,
    sub: &SubProgram,
    depth: u32,
    frame: &mut Frame,
    deeper: &mut [Frame],
    rng: &mut Rng,
    cues: &mut Host<'_, '_>,
    observer: &mut O,
    nested_runs: &mut u32,
) -> Result<(), RejectReason> {
    loop {
        if frame.iterations >= sub.max_iterations {
            return Err(RejectReason::IterationLimit);
        }
        frame.iterations += 1;
        observer.event(Event::Iteration {
            depth,
            iteration: frame.iterations,
        });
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
                    observer.event(Event::Alternatives {
                        depth,
                        choice_set: &frame.c,
                    });
                }
                Step::UpdateCues(UpdateCues::Fetch { reuse, iter_add }) => {
                    // Only reuse reads the previous working set.
                    let prev: &[u32] = if reuse {
                        frame.w_prev.clear();
                        frame.w_prev.extend_from_slice(&frame.w);
                        &frame.w_prev
                    } else {
                        &[]
                    };
                    components::fetch(reuse, iter_add.get(), prev, &mut frame.used, &mut frame.w);
                    observer.event(Event::Cues {
                        depth,
                        working_set: &frame.w,
                    });
                }
                Step::UpdateCues(UpdateCues::TakeTheBest { decision }) => {
                    frame.w.clear();
                    if depth >= program.max_depth {
                        return Err(RejectReason::NestingTooDeep);
                    }
                    let Some(child) = deeper.first_mut() else {
                        return Err(RejectReason::NestingTooDeep);
                    };
                    child.alt_map.clear();
                    child.meta_validity.clear();
                    for (j, used) in frame.used.iter().enumerate() {
                        if !used {
                            child.alt_map.push(j as u32);
                            let validity = sub.gap.cues.get(j).and_then(|c| c.validity);
                            child.meta_validity.push(validity.unwrap_or(f64::NAN));
                        }
                    }
                    child.alternatives = child.alt_map.len();
                    child.parent = Some(id);
                    *nested_runs += 1;
                    let result = run_decision(
                        program,
                        decision,
                        depth + 1,
                        deeper,
                        rng,
                        &mut Host {
                            binding: None,
                            cues: &mut [],
                        },
                        observer,
                        nested_runs,
                    );
                    match result {
                        Ok(()) => {
                            if let Some(child) = deeper.first() {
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
                        // A failing cue is a fault worth reporting; any other rejection of the
                        // meta-decision just leaves no cues.
                        Err(
                            reason @ (RejectReason::CueFailed { .. }
                            | RejectReason::Malformed { .. }),
                        ) => {
                            return Err(reason);
                        }
                        Err(_) => {}
                    }
                    observer.event(Event::Cues {
                        depth,
                        working_set: &frame.w,
                    });
                }
                Step::Assess(_) => {
                    assess(program, sub, frame, rng, cues)?;
                    observer.event(Event::Assessed {
                        depth,
                        rows: n,
                        matrix: &frame.m,
                    });
                }
                Step::Aggregate(agg) => {
                    frame.e_cols = components::aggregate(
                        agg,
                        &frame.m,
                        n,
                        &frame.weights,
                        &mut frame.e,
                        &mut frame.scratch,
                    );
                    observer.event(Event::Aggregated {
                        depth,
                        rows: n,
                        matrix: &frame.e,
                    });
                }
                Step::Order(order) => {
                    components::order(
                        order,
                        &frame.e,
                        n,
                        frame.e_cols,
                        &mut frame.ranks,
                        &mut frame.scratch,
                    );
                    observer.event(Event::Ordered {
                        depth,
                        ranks: &frame.ranks,
                    });
                }
                Step::Take(take) => {
                    components::take(
                        take,
                        &frame.ranks,
                        rng,
                        &mut frame.taken_pos,
                        &mut frame.scratch,
                    );
                    frame.taken.clear();
                    frame.taken.extend(
                        frame
                            .taken_pos
                            .iter()
                            .filter_map(|&p| frame.c.get(p as usize).copied()),
                    );
                    observer.event(Event::Taken {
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
                    observer.event(Event::Accept {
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
                Transition::AcceptOrLoop { .. } => break,
            }
        }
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
        // Cues append their column straight onto M; what they appended is checked.
        let start = frame.m.len();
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
                Some(cue) => cue.evaluate(&frame.c, rng, &mut frame.m),
                None => Err(CueError::new("no implementation was supplied for this cue")),
            },
        };
        let checked = evaluated.and_then(|()| components::check_column(&frame.m, start, &frame.c));
        if let Err(e) = checked {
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

//! The runtime of ahead-of-time compiled programs (`satisfice compile --emit rust`).
//!
//! The compiler can write a program as a Rust module instead of a JSON artifact: one function
//! per decision, its steps in a straight line with their parameters as constants, calling the
//! step functions of this module, which call the same component functions the [`Machine`]
//! runs (`crate::components`, `crate::special`). Cues are reached through [`Cues`], a trait
//! the host implements for its own type, so a call to a cue is static (and inlined) where the
//! [`Machine`] goes through `&mut dyn Cue`; the host passes its cues in gap order and binds
//! nothing by name. A generated module's `run` gives the same [`Decision`] as
//! [`Machine::run_with`] with [`crate::NoObserver`] gives for the same program, cues, seed and
//! remembered cue orders (`tests/aot.rs` holds it to that).
//!
//! What a generated module does not do: observers and traces (run the JSON artifact through a
//! [`Machine`] to explain a decision), host components (their implementations are bound at
//! run time; the compiler refuses them). A rejected iteration that came back to where it
//! started rejects with [`RejectReason::Repeats`] in the same iteration as in the machine
//! (`Frame::watch`, `Frame::repeats`).
//!
//! The items marked hidden are called by generated code only; they are not a stable API.
//!
//! [`Machine`]: crate::Machine
//! [`Machine::run_with`]: crate::Machine::run_with

use crate::RejectReason;
use crate::components::{self, Scratch};
use crate::cue::{Cue, CueError};
use crate::machine::{
    Decision, Memory, Options, chosen_cues, entry_alternatives, previous_working_set, unused_cues,
};
use crate::program::{
    Accept, Aggregate, CueOrder, KeepPolicy, Order, QualityBound, SignedPolicy, SubProgramId, Take,
};
use crate::rng::Rng;
use crate::special;

/// The host's cues for a generated program, by their index in the entry gap's cues (the
/// generated module's `CUES` names them in that order).
pub trait Cues {
    /// Evaluates cue `cue` on the choice set, as [`Cue::evaluate`] does: one value per member
    /// of `choice` pushed onto `out`, leaving what `out` holds alone.
    fn evaluate(
        &mut self,
        cue: usize,
        choice: &[u32],
        rng: &mut Rng,
        out: &mut Vec<f64>,
    ) -> Result<(), CueError>;

    /// Whether every value cue `cue` writes is finite ([`Cue::always_finite`]); the default is
    /// false, which checks every value.
    fn always_finite(&self, cue: usize) -> bool {
        let _ = cue;
        false
    }

    /// Whether cue `cue` gives the same values when asked again ([`Cue::repeatable`]); the
    /// default is false.
    fn repeatable(&self, cue: usize) -> bool {
        let _ = cue;
        false
    }
}

/// The error a missing cue gives, as the [`crate::Machine`] words it.
fn no_implementation() -> CueError {
    CueError::new("no implementation was supplied for this cue")
}

/// Cues as the [`crate::Machine`] takes them, but in gap order (cue `j` is `self[j]`).
impl Cues for [&mut dyn Cue] {
    #[inline]
    fn evaluate(
        &mut self,
        cue: usize,
        choice: &[u32],
        rng: &mut Rng,
        out: &mut Vec<f64>,
    ) -> Result<(), CueError> {
        match self.get_mut(cue) {
            Some(c) => c.evaluate(choice, rng, out),
            None => Err(no_implementation()),
        }
    }

    #[inline]
    fn always_finite(&self, cue: usize) -> bool {
        self.get(cue).is_some_and(|c| c.always_finite())
    }

    #[inline]
    fn repeatable(&self, cue: usize) -> bool {
        self.get(cue).is_some_and(|c| c.repeatable())
    }
}

impl<const K: usize> Cues for [&mut dyn Cue; K] {
    #[inline]
    fn evaluate(
        &mut self,
        cue: usize,
        choice: &[u32],
        rng: &mut Rng,
        out: &mut Vec<f64>,
    ) -> Result<(), CueError> {
        self.as_mut_slice().evaluate(cue, choice, rng, out)
    }

    #[inline]
    fn always_finite(&self, cue: usize) -> bool {
        self.as_slice().always_finite(cue)
    }

    #[inline]
    fn repeatable(&self, cue: usize) -> bool {
        self.as_slice().repeatable(cue)
    }
}

/// No cues: what a meta-decision gets (it reads only meta cues, which the engine computes).
#[derive(Clone, Copy, Debug, Default)]
pub struct NoCues;

impl Cues for NoCues {
    #[inline]
    fn evaluate(
        &mut self,
        _: usize,
        _: &[u32],
        _: &mut Rng,
        _: &mut Vec<f64>,
    ) -> Result<(), CueError> {
        Err(no_implementation())
    }
}

/// What a generated program keeps between runs: the buffers of every nesting depth (reused,
/// so a warm run allocates nothing), Take-The-Last's remembered cue orders, and the last
/// decision's reason. Keep one per thread; one state may serve several generated programs.
#[derive(Debug, Default)]
pub struct State {
    frames: Vec<Frame>,
    memory: Memory,
    reason: Option<RejectReason>,
    nested_runs: u32,
}

impl State {
    /// An empty state.
    pub fn new() -> State {
        State::default()
    }

    /// Forgets every cue order Take-The-Last remembered ([`crate::Machine::forget`]).
    pub fn forget(&mut self) {
        self.memory.clear();
    }

    /// Runs a generated program's entry decision `entry` with `frames` nesting depths; the
    /// entry gap names `named` alternatives (`None`: the host says how many in `options`).
    #[doc(hidden)]
    #[inline]
    pub fn run<F>(
        &mut self,
        program: u64,
        frames: usize,
        named: Option<usize>,
        options: Options,
        entry: F,
    ) -> Decision<'_>
    where
        F: FnOnce(&mut Ctx<'_>, &mut [Frame]) -> Result<(), RejectReason>,
    {
        if self.frames.len() < frames {
            self.frames.resize_with(frames, Frame::default);
        }
        let mut x = Ctx {
            program,
            rng: Rng::new(options.seed),
            nested_runs: 0,
            memory: &mut self.memory,
        };
        let result = match entry_alternatives(named, options.alternatives) {
            Ok(n) => match self.frames.first_mut() {
                Some(first) => {
                    first.alternatives = n;
                    first.alt_map.clear();
                    first.meta_validity.clear();
                    first.parent_names = &[];
                    entry(&mut x, &mut self.frames)
                }
                None => Err(RejectReason::NestingTooDeep),
            },
            Err(reason) => {
                if let Some(first) = self.frames.first_mut() {
                    first.reset(0);
                }
                Err(reason)
            }
        };
        self.nested_runs = x.nested_runs;
        self.reason = result.err();
        let (choice, iterations, unmet) = self.frames.first().map_or((&[][..], 0, None), |f| {
            (f.taken.as_slice(), f.iterations, f.unmet)
        });
        Decision {
            choice,
            accepted: self.reason.is_none(),
            reason: self.reason.as_ref(),
            unmet: crate::machine::unmet_of(self.reason.as_ref(), choice, unmet),
            iterations,
            nested_runs: self.nested_runs,
        }
    }
}

/// What one run shares across its decisions: the random stream, the nested runs so far, and
/// the remembered cue orders.
#[doc(hidden)]
#[derive(Debug)]
pub struct Ctx<'s> {
    program: u64,
    /// The run's random stream.
    pub rng: Rng,
    nested_runs: u32,
    memory: &'s mut Memory,
}

/// A cue of a generated decision's gap: its name (for errors), weight, and whether the
/// engine computes it (a validity meta cue).
#[doc(hidden)]
#[derive(Clone, Copy, Debug)]
pub struct CueInfo {
    /// The cue's name.
    pub name: &'static str,
    /// Its weight for weighted sums.
    pub weight: f64,
    /// Whether it is a meta cue (its values are the caller's cues' validities).
    pub meta: bool,
}

/// Runs decision `id` (with `cues` cues in its gap) in `frames[0]`: resets it, runs `body`
/// (the generated loop) and finishes as the machine does (Take-The-Last remembers the cues
/// that decided; a decision that faulted or never had a choice reports none).
#[doc(hidden)]
#[inline(always)]
pub fn decision<F>(
    x: &mut Ctx<'_>,
    frames: &mut [Frame],
    id: u32,
    cues: usize,
    body: F,
) -> Result<(), RejectReason>
where
    F: FnOnce(&mut Ctx<'_>, &mut Frame, &mut [Frame]) -> Result<(), RejectReason>,
{
    let Some((f, deeper)) = frames.split_first_mut() else {
        return Err(RejectReason::NestingTooDeep);
    };
    f.reset(cues);
    let result = body(x, f, deeper);
    match &result {
        Ok(()) if f.remembers => {
            // `w_fresh` counts the kept part of W, which W starts with.
            let deciding = &f.w[f.w_fresh..];
            x.memory
                .decided(x.program, SubProgramId(id), cues, deciding);
        }
        Ok(()) => {}
        Err(reason) if reason.is_fault() || reason.leaves_no_choice() => f.taken.clear(),
        Err(_) => {}
    }
    result
}

/// The buffers of one decision at one nesting depth, and its steps.
#[doc(hidden)]
#[derive(Debug, Default)]
pub struct Frame {
    alternatives: usize,
    alt_map: Vec<u32>,
    meta_validity: Vec<f64>,
    /// The calling decision's cue names, for the error of a cue without a validity.
    parent_names: &'static [&'static str],
    c: Vec<u32>,
    c_prev: Vec<u32>,
    taken: Vec<u32>,
    taken_pos: Vec<u32>,
    next_unfetched: usize,
    w: Vec<u32>,
    w_prev: Vec<u32>,
    w_fresh: usize,
    remembers: bool,
    used: Vec<bool>,
    m: Vec<f64>,
    e: Vec<f64>,
    e_cols: usize,
    taken_early: bool,
    ranks: Vec<u32>,
    weights: Vec<f64>,
    validities: Vec<f64>,
    scratch: Scratch,
    accepted: bool,
    /// What the last rejected choice failed (see [`crate::Decision::unmet`]).
    unmet: Option<crate::Unmet>,
    iterations: u32,
    /// Where the current iteration started, from the second on ([`Frame::watch`]).
    start: crate::machine::Snapshot,
}

/// Host cue `j`'s column on `choice`, appended to `m` and checked as the machine checks it
/// ([`components::check_answer`]).
#[inline(always)]
fn host_column<C: Cues + ?Sized>(
    cues: &mut C,
    j: usize,
    choice: &[u32],
    rng: &mut Rng,
    m: &mut Vec<f64>,
) -> Result<(), CueError> {
    let start = m.len();
    let finite = cues.always_finite(j);
    cues.evaluate(j, choice, rng, m)?;
    components::check_answer(finite, m, start, choice)
}

#[doc(hidden)]
impl Frame {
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
        if self.used.len() == cues {
            self.used.fill(false);
        } else {
            self.used.clear();
            self.used.resize(cues, false);
        }
        self.m.clear();
        self.e.clear();
        self.e_cols = 0;
        self.taken_early = false;
        self.ranks.clear();
        self.accepted = false;
        self.iterations = 0;
    }

    /// Starts an iteration, or rejects when `max` have run.
    #[inline(always)]
    pub fn iteration(&mut self, max: u32) -> Result<(), RejectReason> {
        if self.iterations >= max {
            return Err(RejectReason::IterationLimit);
        }
        self.iterations += 1;
        Ok(())
    }

    /// Rejects when the choice set is empty.
    #[inline(always)]
    pub fn need_alternatives(&self) -> Result<(), RejectReason> {
        if self.c.is_empty() {
            Err(RejectReason::NoAlternatives)
        } else {
            Ok(())
        }
    }

    /// Rejects when the working set is empty.
    #[inline(always)]
    pub fn need_cues(&self) -> Result<(), RejectReason> {
        if self.w.is_empty() {
            Err(RejectReason::NoCues)
        } else {
            Ok(())
        }
    }

    /// UPDATE_ALTERNATIVES whose result the compiler worked out: C and the next unfetched
    /// alternative.
    #[inline(always)]
    pub fn set_c(&mut self, c: &[u32], next_unfetched: usize) {
        self.c.clear();
        self.c.extend_from_slice(c);
        self.next_unfetched = next_unfetched;
    }

    /// UPDATE_CUES whose result the compiler worked out: W, where its new cues start, and
    /// the used cues.
    #[inline(always)]
    pub fn set_w(&mut self, w: &[u32], w_fresh: usize, used: &[bool]) {
        self.w.clear();
        self.w.extend_from_slice(w);
        self.w_fresh = w_fresh;
        self.used.clear();
        self.used.extend_from_slice(used);
    }

    /// ASSESS over a working set the compiler knows: starts M ...
    #[inline(always)]
    pub fn clear_m(&mut self) {
        self.m.clear();
        self.weights.clear();
    }

    /// ... then appends meta cue `info`'s column on C: the validities of the calling
    /// decision's cues that are the alternatives.
    #[inline(always)]
    pub fn assess_meta(&mut self, info: &CueInfo) -> Result<(), RejectReason> {
        for &a in &self.c {
            let v = self
                .meta_validity
                .get(a as usize)
                .copied()
                .unwrap_or(f64::NAN);
            if v.is_nan() {
                return Err(self.no_validity(a, info));
            }
            self.m.push(v);
        }
        self.weights.push(info.weight);
        Ok(())
    }

    /// The error of a meta cue on alternative `a`, whose cue declares no validity.
    #[cold]
    fn no_validity(&self, a: u32, info: &CueInfo) -> RejectReason {
        let parent_cue = self
            .alt_map
            .get(a as usize)
            .and_then(|&cue| self.parent_names.get(cue as usize))
            .copied()
            .unwrap_or("?");
        RejectReason::CueFailed {
            cue: info.name.to_owned(),
            message: format!("cue `{parent_cue}` declares no validity"),
        }
    }

    /// ... then appends host cue `j`'s column on C, checked.
    #[inline(always)]
    pub fn assess_cue<C: Cues + ?Sized>(
        &mut self,
        x: &mut Ctx<'_>,
        cues: &mut C,
        j: usize,
        info: &CueInfo,
    ) -> Result<(), RejectReason> {
        let checked = host_column(cues, j, &self.c, &mut x.rng, &mut self.m);
        self.assessed(checked, info)
    }

    /// ... or on a choice set the compiler knows (`choice` equals C).
    #[inline(always)]
    pub fn assess_cue_on<C: Cues + ?Sized>(
        &mut self,
        x: &mut Ctx<'_>,
        cues: &mut C,
        j: usize,
        info: &CueInfo,
        choice: &[u32],
    ) -> Result<(), RejectReason> {
        let checked = host_column(cues, j, choice, &mut x.rng, &mut self.m);
        self.assessed(checked, info)
    }

    #[inline(always)]
    fn assessed(
        &mut self,
        checked: Result<(), CueError>,
        info: &CueInfo,
    ) -> Result<(), RejectReason> {
        match checked {
            Ok(()) => {
                self.weights.push(info.weight);
                Ok(())
            }
            Err(e) => Err(RejectReason::CueFailed {
                cue: info.name.to_owned(),
                message: e.message,
            }),
        }
    }

    /// `keep`.
    #[inline(always)]
    pub fn keep(&mut self, policy: KeepPolicy, capacity: usize) {
        // `keep all` with every alternative fetched and room for C leaves C as it is.
        if policy == KeepPolicy::All
            && self.next_unfetched >= self.alternatives
            && capacity >= self.c.len()
        {
            return;
        }
        let prev: &[u32] = if policy == KeepPolicy::All {
            self.c_prev.clear();
            self.c_prev.extend_from_slice(&self.c);
            &self.c_prev
        } else {
            &[]
        };
        components::keep(
            policy,
            capacity,
            prev,
            &self.taken,
            &mut self.next_unfetched,
            self.alternatives,
            &mut self.c,
        );
    }

    /// `keep_untaken`.
    #[inline(always)]
    pub fn keep_untaken(&mut self, capacity: usize) {
        self.c_prev.clear();
        self.c_prev.extend_from_slice(&self.c);
        components::keep_untaken(
            capacity,
            &self.c_prev,
            &self.taken,
            &mut self.next_unfetched,
            self.alternatives,
            &mut self.c,
            &mut self.scratch,
        );
    }

    /// `fetch` in gap order, or (`order` not empty) in the order given: `by_validity`'s,
    /// worked out by the compiler.
    #[inline(always)]
    pub fn fetch(&mut self, order: &[u32], reuse: bool, iter_add: usize) {
        let prev = previous_working_set(&self.w, &mut self.w_prev, reuse);
        self.w_fresh = prev.len();
        if order.is_empty() {
            components::fetch(reuse, iter_add, prev, &mut self.used, &mut self.w);
        } else {
            components::fetch_in_order(
                order.iter().copied(),
                reuse,
                iter_add,
                prev,
                &mut self.used,
                &mut self.w,
            );
        }
    }

    /// The ordered fetches drawn at run time: `random_order` and `take_the_last` (decision
    /// `id`'s remembered order).
    #[inline(always)]
    pub fn fetch_ordered(
        &mut self,
        x: &mut Ctx<'_>,
        id: u32,
        order: CueOrder,
        reuse: bool,
        iter_add: usize,
    ) {
        let prev = previous_working_set(&self.w, &mut self.w_prev, reuse);
        self.w_fresh = prev.len();
        let memory = if order == CueOrder::Last {
            self.remembers = true;
            x.memory.order(x.program, SubProgramId(id))
        } else {
            &[]
        };
        // (Validity order is worked out by the compiler and fetched by `fetch`.)
        components::fetch_ordered(
            order,
            reuse,
            iter_add,
            prev,
            &mut self.used,
            &[],
            memory,
            &mut x.rng,
            &mut self.w,
            &mut self.scratch,
        );
    }

    /// `take_the_best`, before the meta-decision runs in `deeper[0]`: clears W, checks the
    /// depth, and gives the meta-decision the unused cues with their `validities` (NaN for
    /// none; `names` for errors).
    #[inline(always)]
    pub fn meta_begin(
        &mut self,
        x: &mut Ctx<'_>,
        deeper: &mut [Frame],
        depth: u32,
        max_depth: u32,
        validities: &[f64],
        names: &'static [&'static str],
    ) -> Result<(), RejectReason> {
        self.w.clear();
        self.w_fresh = 0;
        if depth >= max_depth {
            return Err(RejectReason::NestingTooDeep);
        }
        let Some(child) = deeper.first_mut() else {
            return Err(RejectReason::NestingTooDeep);
        };
        unused_cues(
            &self.used,
            |j| validities[j],
            &mut child.alt_map,
            &mut child.meta_validity,
        );
        child.alternatives = child.alt_map.len();
        child.parent_names = names;
        x.nested_runs += 1;
        Ok(())
    }

    /// `take_the_best`, after the meta-decision: its choice becomes W. A fault is reported;
    /// any other rejection leaves no cues.
    #[inline(always)]
    pub fn meta_end(
        &mut self,
        deeper: &[Frame],
        result: Result<(), RejectReason>,
    ) -> Result<(), RejectReason> {
        match result {
            Ok(()) => {
                if let Some(child) = deeper.first() {
                    chosen_cues(&child.taken, &child.alt_map, &mut self.w, &mut self.used);
                }
                Ok(())
            }
            Err(reason) if reason.is_fault() => Err(reason),
            Err(_) => Ok(()),
        }
    }

    /// ASSESS (`all_cues`): every cue of W on C into M, each answer checked.
    #[inline(always)]
    pub fn assess<C: Cues + ?Sized>(
        &mut self,
        x: &mut Ctx<'_>,
        cues: &mut C,
        gap: &[CueInfo],
    ) -> Result<(), RejectReason> {
        self.clear_m();
        // By index: each cue's step borrows the frame.
        for k in 0..self.w.len() {
            let Some(j) = self.w.get(k).map(|&j| j as usize) else {
                break;
            };
            let Some(info) = gap.get(j) else {
                return Err(RejectReason::Malformed {
                    message: "a cue index is out of range".to_owned(),
                });
            };
            if info.meta {
                self.assess_meta(info)?;
            } else {
                self.assess_cue(x, cues, j, info)?;
            }
        }
        Ok(())
    }

    /// AGGREGATE `identity`: E is M (the steps after read M).
    #[inline(always)]
    pub fn identity(&mut self) {
        self.e_cols = self.m.len().checked_div(self.c.len()).unwrap_or(0);
    }

    /// AGGREGATE, every component but `identity`; Franklin's rule and log-odds weigh by the
    /// working set's `validities` (per gap cue, NaN for none).
    #[inline(always)]
    pub fn aggregate(&mut self, agg: Aggregate, validities: &[f64]) {
        let weights = if matches!(agg, Aggregate::Franklin | Aggregate::LogOdds) {
            self.validities.clear();
            self.validities
                .extend(self.w.iter().map(|&j| validities[j as usize]));
            &self.validities
        } else {
            &self.weights
        };
        self.e_cols = components::aggregate(
            agg,
            &self.m,
            self.c.len(),
            weights,
            &mut self.e,
            &mut self.scratch,
        );
    }

    /// AGGREGATE `signed` on a choice set of `N` alternatives the compiler knows (small):
    /// [`components::aggregate`]'s sums, in the same order, in a fixed-size array.
    #[inline(always)]
    pub fn signed<const N: usize>(&mut self, policy: SignedPolicy) {
        let rest = if policy == SignedPolicy::Dawes {
            -1.0
        } else {
            0.0
        };
        let mut e = [0.0f64; N];
        for column in self.m.chunks_exact(N) {
            for (slot, v) in e.iter_mut().zip(column) {
                *slot += if *v > 0.0 { 1.0 } else { rest };
            }
        }
        self.e.clear();
        self.e.extend_from_slice(&e);
        self.e_cols = 1;
    }

    /// ORDER; `e_is_m` after `identity`. With `fused`, a one-column evaluation goes straight
    /// to the choice that TAKE would make ([`special::take_by_value`]).
    #[inline(always)]
    pub fn order(&mut self, x: &mut Ctx<'_>, order: Order, e_is_m: bool, fused: Option<Take>) {
        let n = self.c.len();
        let e = if e_is_m { &self.m } else { &self.e };
        if let Some(take) = fused
            && self.e_cols == 1
        {
            special::take_by_value(order, take, &e[..n], &mut x.rng, &mut self.taken_pos);
            self.taken_early = true;
            return;
        }
        if !special::order_pair(order, e, n, self.e_cols, &mut self.ranks) {
            components::order(order, e, n, self.e_cols, &mut self.ranks, &mut self.scratch);
        }
    }

    /// TAKE (from the ranks, unless ORDER already took).
    #[inline(always)]
    pub fn take(&mut self, x: &mut Ctx<'_>, take: Take) {
        if self.taken_early {
            self.taken_early = false;
        } else if take == Take::EliminateByAspects {
            components::eliminate_by_aspects(
                &self.m,
                self.c.len(),
                &self.weights,
                &mut x.rng,
                &mut self.taken_pos,
            );
        } else {
            components::take(
                take,
                &self.ranks,
                &mut x.rng,
                &mut self.taken_pos,
                &mut self.scratch,
            );
        }
        self.take_positions();
    }

    /// TAKE of the k best or a screen, which read the thresholds and M as well as the ranks.
    #[inline(always)]
    pub fn take_screened(&mut self, x: &mut Ctx<'_>, take: Take, quality: &[QualityBound]) {
        let n = self.c.len();
        match take {
            Take::KBest {
                k,
                screen,
                random_ties,
            } => components::k_best(
                k,
                screen,
                random_ties,
                &self.ranks,
                &self.m,
                n,
                &self.w,
                quality,
                &mut x.rng,
                &mut self.taken_pos,
                &mut self.scratch,
            ),
            Take::Screen(screen) => {
                components::screen(screen, &self.m, n, &self.w, quality, &mut self.taken_pos)
            }
            other => components::take(
                other,
                &self.ranks,
                &mut x.rng,
                &mut self.taken_pos,
                &mut self.scratch,
            ),
        }
        self.take_positions();
    }

    /// ACCEPT.
    #[inline(always)]
    pub fn accept(&mut self, accept: Accept, quality: &[QualityBound]) {
        self.accepted = components::accept(
            accept,
            &self.taken_pos,
            &self.m,
            self.c.len(),
            &self.w,
            quality,
        );
        self.unmet = if self.accepted {
            None
        } else {
            components::unmet(accept, &self.taken_pos, &self.c, &self.m, &self.w, quality)
        };
    }

    /// Whether ACCEPT accepted the choice.
    #[inline(always)]
    pub fn accepted(&self) -> bool {
        self.accepted
    }

    /// A' as alternatives, from TAKE's positions in C.
    #[inline(always)]
    fn take_positions(&mut self) {
        self.taken.clear();
        self.taken.extend(
            self.taken_pos
                .iter()
                .filter_map(|&p| self.c.get(p as usize).copied()),
        );
    }

    fn state(&self) -> crate::machine::FrameState<'_> {
        crate::machine::FrameState {
            c: &self.c,
            taken: &self.taken,
            next_unfetched: self.next_unfetched,
            w: &self.w,
            used: &self.used,
        }
    }

    /// Remembers where this iteration starts, from the machine's first watched iteration on,
    /// so that [`Frame::repeats`] can tell whether it came back there.
    #[inline(always)]
    pub fn watch(&mut self, x: &Ctx<'_>) {
        if self.iterations >= crate::machine::WATCH_FROM {
            let mut start = std::mem::take(&mut self.start);
            start.save(self.state(), x.rng.position(), x.nested_runs);
            self.start = start;
        }
    }

    /// After a rejected iteration: rejects with [`RejectReason::Repeats`] when it came back to
    /// where it started with cues that give the same values again (`cues`, the gap's cue
    /// table, says which are meta cues), as the machine does.
    #[inline(always)]
    pub fn repeats<C: Cues + ?Sized>(
        &self,
        x: &Ctx<'_>,
        cues: &C,
        info: &[CueInfo],
    ) -> Result<(), RejectReason> {
        let repeatable =
            |j: &u32| info.get(*j as usize).is_some_and(|c| c.meta) || cues.repeatable(*j as usize);
        if self.iterations >= crate::machine::WATCH_FROM
            && x.nested_runs == self.start.nested_runs
            && self.start.is(self.state(), x.rng.position())
            && self.w.iter().all(repeatable)
        {
            return Err(RejectReason::Repeats);
        }
        Ok(())
    }
}

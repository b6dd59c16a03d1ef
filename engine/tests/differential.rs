//! Differential test: the engine against a straightforward reference implementation of
//! `docs/semantics.md` (the loop of §2 and the components of §3 and §4), written here from
//! that text, without calling any engine code.
//!
//! Each case is a seeded random problem (alternatives, table cues with signed zeros, huge and
//! tiny finite values and ties, a cue that depends on the whole choice set, sometimes a cue that
//! fails, validities, weights, quality thresholds) and a random assembly drawn from every
//! parameter value of every component of both shipped libraries, sometimes with a random
//! take-the-best meta-decision, and sometimes with host components in any slot but ASSESS
//! (each a function defined once below, which sometimes fails or breaks its slot's contract
//! or its declared guarantees; the reference checks what semantics §5 says the machine
//! checks). Both implementations run it twice with two seeds, on one machine, so that
//! Take-The-Last's second run starts from what the first remembered; every iteration of the
//! entry decision (C, W, E, ranks, A', the verdict) and the outcome must agree.
//!
//! `SATISFICE_DIFFERENTIAL_CASES=N` runs more cases than CI's default.

#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::panic,
    reason = "tests fail by panicking"
)]

use satisfice_engine::host;
use satisfice_engine::program::*;
use satisfice_engine::{
    CueError, Event, Machine, Observer, Options, PROGRAM_FORMAT_VERSION, Program, RejectReason,
};

// ---- the seeded generator, from its documented contract (engine/src/rng.rs) ----------------

/// SplitMix64 with Lemire's unbiased bounded draws and a Fisher-Yates shuffle.
#[derive(Clone)]
struct Gen(u64);

impl Gen {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// Uniform in `[0, n)`: Lemire's multiply-and-reject.
    fn below(&mut self, n: u64) -> u64 {
        if n == 0 {
            return 0;
        }
        let mut m = u128::from(self.next()) * u128::from(n);
        if (m as u64) < n {
            let threshold = n.wrapping_neg() % n;
            while (m as u64) < threshold {
                m = u128::from(self.next()) * u128::from(n);
            }
        }
        (m >> 64) as u64
    }

    /// Uniform in `[0, 1)`: the top 53 bits of a draw.
    fn next_f64(&mut self) -> f64 {
        (self.next() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }

    fn shuffle(&mut self, items: &mut [usize]) {
        for i in (1..items.len()).rev() {
            let j = self.below(i as u64 + 1) as usize;
            items.swap(i, j);
        }
    }

    fn pick<T: Clone>(&mut self, items: &[T]) -> T {
        items[self.below(items.len() as u64) as usize].clone()
    }

    fn chance(&mut self, percent: u64) -> bool {
        self.below(100) < percent
    }
}

// ---- the reference ---------------------------------------------------------------------------

/// A cue of a random problem.
#[derive(Clone, Debug)]
enum RefCue {
    /// A value per alternative (possibly non-finite, which is a cue failure).
    Table(Vec<f64>),
    /// Depends on the whole choice set: the member at position `i` of C gets `len - 2i`.
    Position,
}

impl RefCue {
    fn values(&self, c: &[usize]) -> Vec<f64> {
        match self {
            RefCue::Table(t) => c.iter().map(|&a| t[a]).collect(),
            RefCue::Position => (0..c.len())
                .map(|i| c.len() as f64 - 2.0 * i as f64)
                .collect(),
        }
    }
}

/// What the reference reports about each iteration of the entry decision.
#[derive(Clone, Debug, Default, PartialEq)]
struct Iteration {
    c: Vec<u32>,
    w: Vec<u32>,
    e: Vec<f64>,
    ranks: Vec<u32>,
    taken: Vec<u32>,
    accepted: Option<bool>,
}

#[derive(Clone, Debug, PartialEq)]
struct Outcome {
    choice: Vec<u32>,
    accepted: bool,
    reason: Option<String>,
    iterations: u32,
    nested_runs: u32,
}

/// Why a reference decision was rejected; cue failures carry the cue's name.
#[derive(Clone, Debug, PartialEq)]
enum Reject {
    NoAlternatives,
    NoCues,
    IterationLimit,
    Repeats,
    CueFailed(String),
    NestingTooDeep,
    ComponentFailed(String),
    GuaranteeBroken(String),
}

impl Reject {
    fn describe(&self) -> String {
        match self {
            Reject::NoAlternatives => "no_alternatives".into(),
            Reject::NoCues => "no_cues".into(),
            Reject::IterationLimit => "iteration_limit".into(),
            Reject::Repeats => "repeats".into(),
            Reject::CueFailed(c) => format!("cue_failed {c}"),
            Reject::NestingTooDeep => "nesting_too_deep".into(),
            Reject::ComponentFailed(c) => format!("component_failed {c}"),
            Reject::GuaranteeBroken(c) => format!("guarantee_broken {c}"),
        }
    }
}

struct Reference<'p> {
    program: &'p Program,
    cues: &'p [RefCue],
    rng: Gen,
    nested_runs: u32,
    log: Vec<Iteration>,
    /// Take-The-Last's remembered cue order per decision, kept between runs.
    memory: &'p mut std::collections::HashMap<usize, Vec<usize>>,
}

/// The alternatives of one decision being run: for a meta-decision, its alternatives are the
/// caller's cues `map[i]` with validities `validity[i]`.
struct Frame {
    alternatives: usize,
    validity: Vec<Option<f64>>,
}

/// Reals compared as reals (so `-0.0 == 0.0`).
fn cmp(a: f64, b: f64) -> std::cmp::Ordering {
    a.partial_cmp(&b).expect("finite")
}

/// Dense ranks from a strict "better than" and an "equal to": the number of distinct classes
/// of alternatives strictly better.
fn dense_from(
    n: usize,
    better: impl Fn(usize, usize) -> bool,
    equal: impl Fn(usize, usize) -> bool,
) -> Vec<u32> {
    (0..n)
        .map(|i| {
            let mut classes: Vec<usize> = Vec::new();
            for j in 0..n {
                if better(j, i) && !classes.iter().any(|&k| equal(k, j)) {
                    classes.push(j);
                }
            }
            classes.len() as u32
        })
        .collect()
}

fn dense_by_score(scores: &[f64]) -> Vec<u32> {
    dense_from(
        scores.len(),
        |j, i| scores[j] > scores[i],
        |a, b| scores[a] == scores[b],
    )
}

/// Exact binary arithmetic for the sum's overflow path: a value is `±mag · 2^-2148` with
/// `mag` a big unsigned integer (2^-2148 is the smallest product of two subnormals).
#[derive(Clone, Copy, Debug, PartialEq)]
struct Exact {
    negative: bool,
    mag: [u64; Exact::LIMBS],
}

impl Exact {
    const LIMBS: usize = 72;
    const BIAS: i64 = 2148;

    fn zero() -> Exact {
        Exact {
            negative: false,
            mag: [0; Exact::LIMBS],
        }
    }

    /// `sign · m · 2^e` of a finite f64.
    fn parts(x: f64) -> (bool, u64, i64) {
        let bits = x.to_bits();
        let exp = ((bits >> 52) & 0x7ff) as i64;
        let frac = bits & ((1 << 52) - 1);
        if exp == 0 {
            (bits >> 63 == 1, frac, -1074)
        } else {
            (bits >> 63 == 1, frac | (1 << 52), exp - 1075)
        }
    }

    fn from_scaled(negative: bool, m: u128, e: i64) -> Exact {
        let mut x = Exact::zero();
        if m == 0 {
            return x;
        }
        x.negative = negative;
        let shift = (e + Exact::BIAS) as usize;
        let (word, bit) = (shift / 64, shift % 64);
        for (k, part) in [m as u64, (m >> 64) as u64].into_iter().enumerate() {
            x.mag[word + k] |= part << bit;
            if bit > 0 {
                x.mag[word + k + 1] |= part >> (64 - bit);
            }
        }
        x
    }

    /// The exact product of two f64s.
    fn product(a: f64, b: f64) -> Exact {
        let (na, ma, ea) = Exact::parts(a);
        let (nb, mb, eb) = Exact::parts(b);
        Exact::from_scaled(na != nb, u128::from(ma) * u128::from(mb), ea + eb)
    }

    fn top_bit(&self) -> Option<usize> {
        (0..Exact::LIMBS)
            .rev()
            .find(|&k| self.mag[k] != 0)
            .map(|k| k * 64 + 63 - self.mag[k].leading_zeros() as usize)
    }

    fn bit(&self, i: usize) -> u64 {
        (self.mag[i / 64] >> (i % 64)) & 1
    }

    fn cmp_mag(&self, other: &Exact) -> std::cmp::Ordering {
        for k in (0..Exact::LIMBS).rev() {
            match self.mag[k].cmp(&other.mag[k]) {
                std::cmp::Ordering::Equal => continue,
                o => return o,
            }
        }
        std::cmp::Ordering::Equal
    }

    fn add_mag(a: &[u64; Exact::LIMBS], b: &[u64; Exact::LIMBS]) -> [u64; Exact::LIMBS] {
        let mut out = [0u64; Exact::LIMBS];
        let mut carry = 0u64;
        for k in 0..Exact::LIMBS {
            let (s1, c1) = a[k].overflowing_add(b[k]);
            let (s2, c2) = s1.overflowing_add(carry);
            out[k] = s2;
            carry = u64::from(c1) + u64::from(c2);
        }
        out
    }

    fn sub_mag(a: &[u64; Exact::LIMBS], b: &[u64; Exact::LIMBS]) -> [u64; Exact::LIMBS] {
        let mut out = [0u64; Exact::LIMBS];
        let mut borrow = 0u64;
        for k in 0..Exact::LIMBS {
            let (d1, b1) = a[k].overflowing_sub(b[k]);
            let (d2, b2) = d1.overflowing_sub(borrow);
            out[k] = d2;
            borrow = u64::from(b1) + u64::from(b2);
        }
        out
    }

    /// The exact sum.
    fn plus(&self, other: &Exact) -> Exact {
        if self.negative == other.negative {
            return Exact {
                negative: self.negative,
                mag: Exact::add_mag(&self.mag, &other.mag),
            };
        }
        match self.cmp_mag(other) {
            std::cmp::Ordering::Less => Exact {
                negative: other.negative,
                mag: Exact::sub_mag(&other.mag, &self.mag),
            },
            _ => Exact {
                negative: self.negative,
                mag: Exact::sub_mag(&self.mag, &other.mag),
            },
        }
    }

    /// Rounded to 53 significant bits, to nearest, ties to even (f64's precision, with no bound
    /// on the exponent).
    fn round53(mut self) -> Exact {
        let Some(top) = self.top_bit() else {
            return Exact::zero();
        };
        if top < 53 {
            return self;
        }
        let cut = top - 52;
        let guard = self.bit(cut - 1) == 1;
        let sticky = (0..cut - 1).any(|i| self.bit(i) == 1);
        let up = guard && (sticky || self.bit(cut) == 1);
        for i in 0..cut {
            self.mag[i / 64] &= !(1u64 << (i % 64));
        }
        if up {
            let mut unit = [0u64; Exact::LIMBS];
            unit[cut / 64] = 1 << (cut % 64);
            self.mag = Exact::add_mag(&self.mag, &unit);
        }
        self
    }

    /// The nearest f64, or ±`f64::MAX` beyond the finite range.
    fn to_f64_saturating(self) -> f64 {
        let Some(top) = self.top_bit() else {
            return 0.0;
        };
        if top as i64 - Exact::BIAS > 1023 {
            return if self.negative { -f64::MAX } else { f64::MAX };
        }
        // The top 64 bits, the rest folded into a sticky bit, then scaled by powers of two.
        let low = top.saturating_sub(63);
        let mut head = 0u64;
        for i in (low..=top).rev() {
            head = (head << 1) | self.bit(i);
        }
        if (0..low).any(|i| self.bit(i) == 1) {
            head |= 1;
        }
        let mut value = head as f64;
        let mut e = low as i64 - Exact::BIAS;
        while e > 0 {
            let step = e.min(512);
            value *= 2f64.powi(step as i32);
            e -= step;
        }
        while e < 0 {
            let step = (-e).min(512);
            value /= 2f64.powi(step as i32);
            e += step;
        }
        let value = if value.is_finite() { value } else { f64::MAX };
        if self.negative { -value } else { value }
    }
}

/// `Σ w·v` in column order with f64's precision and no bound on the exponent (each product
/// and each partial sum rounded once), saturated at ±`f64::MAX`.
fn unbounded_dot(terms: &[(f64, f64)]) -> f64 {
    let mut acc = Exact::zero();
    for &(w, v) in terms {
        let term = Exact::product(w, v).round53();
        acc = acc.plus(&term).round53();
    }
    acc.to_f64_saturating()
}

/// What a reference iteration starts from: choice set, choice, fetched alternatives, working
/// set, used cues, the stream's state and the nested runs so far.
type Snapshot = (
    Vec<usize>,
    Vec<usize>,
    Vec<bool>,
    Vec<usize>,
    Vec<bool>,
    u64,
    u32,
);

fn snapshot(
    c: &[usize],
    taken: &[usize],
    fetched: &[bool],
    w: &[usize],
    used: &[bool],
    rng: u64,
    nested_runs: u32,
) -> Snapshot {
    (
        c.to_vec(),
        taken.to_vec(),
        fetched.to_vec(),
        w.to_vec(),
        used.to_vec(),
        rng,
        nested_runs,
    )
}

impl Reference<'_> {
    /// Runs sub-program `id` at `depth`.
    fn decide(
        &mut self,
        id: usize,
        depth: u32,
        frame: &Frame,
    ) -> (Result<(), Reject>, Vec<usize>, u32) {
        let sub = &self.program.subprograms[id];
        let steps: Vec<Step> = sub.states.iter().map(|s| s.step).collect();
        let gap = &sub.gap;
        let mut c: Vec<usize> = Vec::new();
        let mut taken: Vec<usize> = Vec::new();
        let mut fetched = vec![false; frame.alternatives];
        let mut w: Vec<usize> = Vec::new();
        let mut used = vec![false; gap.cues.len()];
        let mut iterations = 0u32;
        // Where the working set's fresh cues start (for Take-The-Last's memory), and whether
        // this decision remembers which cues decided.
        let mut fresh;
        let mut remembers = false;
        // The engine watches for a repeating state only when it can see all of it: no host
        // step, no remembered order (semantics §2.3).
        let watches = !self.program.subprograms.iter().any(|sub| {
            sub.states.iter().any(|st| {
                matches!(
                    st.step,
                    Step::Host(_)
                        | Step::UpdateCues(UpdateCues::FetchOrdered {
                            order: CueOrder::Last,
                            ..
                        })
                )
            })
        });
        loop {
            if iterations >= sub.max_iterations {
                return (Err(Reject::IterationLimit), taken, iterations);
            }
            iterations += 1;
            // Where this iteration starts, to see whether it comes back there: every cue of
            // these problems gives the same values on the same choice set.
            let start = snapshot(
                &c,
                &taken,
                &fetched,
                &w,
                &used,
                self.rng.0,
                self.nested_runs,
            );
            let mut record = Iteration::default();
            macro_rules! fail {
                ($reason:expr) => {{
                    self.keep_log(depth, record);
                    return ($reason, Vec::new(), iterations);
                }};
            }
            // UPDATE_ALTERNATIVES: keep, keep_untaken or a host component.
            let capacity_of = |capacity: Limit| match capacity {
                Limit::Unlimited => usize::MAX,
                Limit::AtMost(k) => k as usize,
            };
            let (kept, cap): (Vec<usize>, usize) = match steps[0] {
                Step::UpdateAlternatives(UpdateAlternatives::Keep { policy, capacity }) => (
                    match policy {
                        KeepPolicy::All => c.clone(),
                        KeepPolicy::Taken => taken.clone(),
                        KeepPolicy::None => Vec::new(),
                    },
                    capacity_of(capacity),
                ),
                Step::UpdateAlternatives(UpdateAlternatives::KeepUntaken { capacity }) => (
                    c.iter().copied().filter(|a| !taken.contains(a)).collect(),
                    capacity_of(capacity),
                ),
                Step::Host(h) => {
                    let id = self.host_id(h);
                    match host_alternatives(frame.alternatives, &taken, self.fault(h)) {
                        Err(()) => fail!(Err(Reject::ComponentFailed(id))),
                        Ok(out) => {
                            if !distinct_below(&out, frame.alternatives) {
                                fail!(Err(Reject::GuaranteeBroken(id)));
                            }
                            (out, 0)
                        }
                    }
                }
                other => panic!("not an update_alternatives step: {other:?}"),
            };
            if matches!(steps[0], Step::Host(_)) {
                c = kept;
            } else {
                c = kept.into_iter().take(cap).collect();
                for (a, f) in fetched.iter_mut().enumerate() {
                    if c.len() >= cap {
                        break;
                    }
                    if !*f {
                        *f = true;
                        c.push(a);
                    }
                }
            }
            record.c = c.iter().map(|&a| a as u32).collect();
            if c.is_empty() {
                self.keep_log(depth, record);
                return (Err(Reject::NoAlternatives), taken, iterations);
            }
            // UPDATE_CUES.
            match steps[1] {
                Step::UpdateCues(UpdateCues::Fetch { reuse, iter_add }) => {
                    let add = match iter_add {
                        Limit::Unlimited => usize::MAX,
                        Limit::AtMost(k) => k as usize,
                    };
                    if !reuse {
                        w.clear();
                    }
                    fresh = w.len();
                    let mut added = 0;
                    for (j, u) in used.iter_mut().enumerate() {
                        if added >= add {
                            break;
                        }
                        if !*u {
                            *u = true;
                            w.push(j);
                            added += 1;
                        }
                    }
                }
                Step::UpdateCues(UpdateCues::FetchOrdered {
                    order,
                    reuse,
                    iter_add,
                }) => {
                    let add = match iter_add {
                        Limit::Unlimited => usize::MAX,
                        Limit::AtMost(k) => k as usize,
                    };
                    let mut unused: Vec<usize> =
                        (0..gap.cues.len()).filter(|&j| !used[j]).collect();
                    match order {
                        // Most valid first, cues without a validity last, ties in gap order.
                        CueOrder::Validity => unused.sort_by(|&a, &b| {
                            let key = |j: usize| gap.cues[j].validity.unwrap_or(f64::NEG_INFINITY);
                            cmp(key(b), key(a))
                        }),
                        // The remembered order, then the cues it does not hold in gap order.
                        CueOrder::Last => {
                            remembers = true;
                            let memory = self.memory.get(&id).cloned().unwrap_or_default();
                            let mut ordered: Vec<usize> = memory
                                .iter()
                                .copied()
                                .filter(|j| unused.contains(j))
                                .collect();
                            ordered.extend(unused.iter().copied().filter(|j| !memory.contains(j)));
                            unused = ordered;
                        }
                        // A partial Fisher-Yates shuffle from the front: one draw per cue added.
                        CueOrder::Random => {
                            for k in 0..add.min(unused.len()) {
                                let pick = k + self.rng.below((unused.len() - k) as u64) as usize;
                                unused.swap(k, pick);
                            }
                        }
                        other => panic!("the reference does not know {other:?}"),
                    }
                    if !reuse {
                        w.clear();
                    }
                    fresh = w.len();
                    for j in unused.into_iter().take(add) {
                        used[j] = true;
                        w.push(j);
                    }
                }
                Step::Host(h) => {
                    let hid = self.host_id(h);
                    match host_cues(gap.cues.len(), &w, &used, self.fault(h)) {
                        Err(()) => fail!(Err(Reject::ComponentFailed(hid))),
                        Ok(out) => {
                            if !distinct_below(&out, gap.cues.len()) {
                                fail!(Err(Reject::GuaranteeBroken(hid)));
                            }
                            fresh = out.iter().take_while(|j| w.contains(j)).count();
                            for &j in &out {
                                used[j] = true;
                            }
                            w = out;
                        }
                    }
                }
                Step::UpdateCues(UpdateCues::TakeTheBest { decision }) => {
                    w.clear();
                    fresh = 0;
                    if depth >= self.program.max_depth {
                        self.keep_log(depth, record);
                        return (Err(Reject::NestingTooDeep), Vec::new(), iterations);
                    }
                    let map: Vec<usize> = (0..gap.cues.len()).filter(|&j| !used[j]).collect();
                    let nested = Frame {
                        alternatives: map.len(),
                        validity: map.iter().map(|&j| gap.cues[j].validity).collect(),
                    };
                    self.nested_runs += 1;
                    let (result, choice, _) = self.decide(decision.index(), depth + 1, &nested);
                    match result {
                        Ok(()) => {
                            for a in choice {
                                w.push(map[a]);
                                used[map[a]] = true;
                            }
                        }
                        Err(Reject::CueFailed(cue)) => {
                            self.keep_log(depth, record);
                            return (Err(Reject::CueFailed(cue)), Vec::new(), iterations);
                        }
                        Err(_) => {}
                    }
                }
                _ => panic!("not an update_cues step"),
            }
            record.w = w.iter().map(|&j| j as u32).collect();
            if w.is_empty() {
                self.keep_log(depth, record);
                return (Err(Reject::NoCues), taken, iterations);
            }
            // ASSESS: all cues, checked.
            let n = c.len();
            let mut m: Vec<Vec<f64>> = Vec::new(); // columns
            for &j in &w {
                let spec = &gap.cues[j];
                let column: Vec<f64> = match spec.meta {
                    Some(MetaCueKind::Validity) => {
                        let mut col = Vec::new();
                        for &a in &c {
                            match frame.validity[a] {
                                Some(v) => col.push(v),
                                None => {
                                    self.keep_log(depth, record);
                                    return (
                                        Err(Reject::CueFailed(spec.name.clone())),
                                        Vec::new(),
                                        iterations,
                                    );
                                }
                            }
                        }
                        col
                    }
                    None => self.cues[j].values(&c),
                };
                if column.iter().any(|v| !v.is_finite()) {
                    self.keep_log(depth, record);
                    return (
                        Err(Reject::CueFailed(spec.name.clone())),
                        Vec::new(),
                        iterations,
                    );
                }
                m.push(column);
            }
            let weights: Vec<f64> = w.iter().map(|&j| gap.cues[j].weight).collect();
            let validities: Vec<Option<f64>> = w.iter().map(|&j| gap.cues[j].validity).collect();
            // AGGREGATE.
            let e: Vec<Vec<f64>> = match steps[3] {
                Step::Aggregate(agg) => aggregate(agg, &m, n, &weights, &validities),
                Step::Host(h) => {
                    let hid = self.host_id(h);
                    match host_aggregate(&m, n, self.fault(h)) {
                        Err(()) => fail!(Err(Reject::ComponentFailed(hid))),
                        Ok(column) => {
                            if column.len() != n || column.iter().any(|v| !v.is_finite()) {
                                fail!(Err(Reject::GuaranteeBroken(hid)));
                            }
                            vec![column]
                        }
                    }
                }
                other => panic!("not an aggregate step: {other:?}"),
            };
            record.e = e.iter().flatten().copied().collect();
            // ORDER.
            let ranks = match steps[4] {
                Step::Order(order) => order_ranks(order, &e, n),
                Step::Host(h) => {
                    let hid = self.host_id(h);
                    match host_order(&e[0], self.fault(h)) {
                        Err(()) => fail!(Err(Reject::ComponentFailed(hid))),
                        Ok(ranks) => {
                            if ranks.len() != n || ranks.iter().any(|&r| r as usize >= n) {
                                fail!(Err(Reject::GuaranteeBroken(hid)));
                            }
                            ranks
                        }
                    }
                }
                other => panic!("not an order step: {other:?}"),
            };
            record.ranks = ranks.clone();
            // TAKE.
            let take = match steps[5] {
                Step::Take(take) => Taking::Builtin(take),
                Step::Host(h) => {
                    let hid = self.host_id(h);
                    let positions = match host_take(&ranks, self.fault(h)) {
                        Err(()) => fail!(Err(Reject::ComponentFailed(hid))),
                        Ok(p) => p,
                    };
                    let ordered = positions.windows(2).all(|x| x[0] < x[1]);
                    if !ordered
                        || positions.iter().any(|&p| p >= n)
                        || !self.size_allowed(h, positions.len())
                    {
                        fail!(Err(Reject::GuaranteeBroken(hid)));
                    }
                    Taking::Host(positions)
                }
                other => panic!("not a take step: {other:?}"),
            };
            let positions = match take {
                Taking::Host(positions) => positions,
                Taking::Builtin(Take::EliminateByAspects) => {
                    self.eliminate_by_aspects(&m, n, &weights)
                }
                Taking::Builtin(Take::KBest {
                    k,
                    screen,
                    random_ties,
                }) => self.k_best(
                    k as usize,
                    screen,
                    random_ties,
                    &ranks,
                    &m,
                    &w,
                    &gap.quality,
                ),
                Taking::Builtin(Take::Screen(screen)) => (0..n)
                    .filter(|&p| passes(screen, p, &m, &w, &gap.quality))
                    .collect(),
                Taking::Builtin(other) => self.take(other, &ranks),
            };
            taken = positions.iter().map(|&p| c[p]).collect();
            record.taken = taken.iter().map(|&a| a as u32).collect();
            // ACCEPT.
            let satisficing = !positions.is_empty()
                && positions
                    .iter()
                    .all(|&p| passes(Screen::Conjunctive, p, &m, &w, &gap.quality));
            let holds = |rel: SizeRel, size: usize, bound: usize| match rel {
                SizeRel::Eq => size == bound,
                SizeRel::Neq => size != bound,
                SizeRel::Lt => size < bound,
                SizeRel::Leq => size <= bound,
                SizeRel::Gt => size > bound,
                SizeRel::Geq => size >= bound,
            };
            let accepted = match steps[6] {
                Step::Accept(Accept::Always) => true,
                Step::Accept(Accept::Size { rel, n: bound }) => {
                    holds(rel, taken.len(), bound as usize)
                }
                // A threshold on a cue outside W cannot be confirmed, so it is not met.
                Step::Accept(Accept::Satisficing) => satisficing,
                Step::Accept(Accept::Thresholds { rel, n: bound }) => {
                    holds(rel, taken.len(), bound as usize)
                        && positions
                            .iter()
                            .all(|&p| passes(Screen::Conjunctive, p, &m, &w, &gap.quality))
                }
                Step::Host(h) => {
                    let hid = self.host_id(h);
                    let Ok(accepted) = host_accept(positions.len(), iterations, self.fault(h))
                    else {
                        fail!(Err(Reject::ComponentFailed(hid)));
                    };
                    let spec = &self.program.components[h.index as usize];
                    if accepted
                        && (!self.size_allowed(h, positions.len())
                            || (spec.enforces_quality && !satisficing))
                    {
                        fail!(Err(Reject::GuaranteeBroken(hid)));
                    }
                    accepted
                }
                other => panic!("not an accept step: {other:?}"),
            };
            record.accepted = Some(accepted);
            self.keep_log(depth, record);
            if accepted {
                // Take-The-Last: the cues the accepted iteration added move to the front of
                // the remembered order (which starts as gap order).
                if remembers {
                    let deciding = &w[fresh..];
                    let order = self
                        .memory
                        .entry(id)
                        .or_insert_with(|| (0..gap.cues.len()).collect());
                    order.retain(|j| !deciding.contains(j));
                    for (k, &j) in deciding.iter().enumerate() {
                        order.insert(k, j);
                    }
                }
                return (Ok(()), taken, iterations);
            }
            // A rejected iteration (not the first) that came back to where it started would
            // be repeated by every later one.
            let now = snapshot(
                &c,
                &taken,
                &fetched,
                &w,
                &used,
                self.rng.0,
                self.nested_runs,
            );
            if watches && iterations >= 2 && now == start {
                return (Err(Reject::Repeats), taken, iterations);
            }
        }
    }

    fn host_id(&self, h: HostStep) -> String {
        self.program.components[h.index as usize].id.clone()
    }

    fn fault(&self, h: HostStep) -> Fault {
        fault_of(&self.program.components[h.index as usize].params)
    }

    /// Whether a host TAKE or ACCEPT declares that a choice of `size` can come out of it.
    fn size_allowed(&self, h: HostStep, size: usize) -> bool {
        self.program.components[h.index as usize]
            .sizes
            .is_none_or(|sizes| sizes.contains(size))
    }

    /// `eliminate_by_aspects`: of the cues some but not all of C score above 0 on, one drawn
    /// with probability proportional to its weight (a negative weight counts as 0; uniformly
    /// when no weight is positive or the total is not finite); A' = those above 0 on it, or
    /// all of C when no cue discriminates.
    fn eliminate_by_aspects(&mut self, m: &[Vec<f64>], n: usize, weights: &[f64]) -> Vec<usize> {
        let aspects: Vec<(f64, &Vec<f64>)> = m
            .iter()
            .zip(weights)
            .filter(|(col, _)| {
                let having = col.iter().filter(|v| **v > 0.0).count();
                having > 0 && having < n
            })
            .map(|(col, w)| (w.max(0.0), col))
            .collect();
        if aspects.is_empty() {
            return (0..n).collect();
        }
        let total: f64 = aspects.iter().map(|(w, _)| w).sum();
        let chosen = if total > 0.0 && total.is_finite() {
            let mut target = self.rng.next_f64() * total;
            let positive: Vec<&(f64, &Vec<f64>)> =
                aspects.iter().filter(|(w, _)| *w > 0.0).collect();
            let mut pick = positive.last().map(|(_, c)| *c);
            for (w, c) in &positive {
                if target < *w {
                    pick = Some(*c);
                    break;
                }
                target -= w;
            }
            pick.expect("a positive weight")
        } else {
            aspects[self.rng.below(aspects.len() as u64) as usize].1
        };
        (0..n).filter(|&p| chosen[p] > 0.0).collect()
    }

    fn keep_log(&mut self, depth: u32, record: Iteration) {
        if depth == 0 {
            self.log.push(record);
        }
    }

    /// `take_k_best`: the screened positions, best rank first, ties by the cues in working-set
    /// order (higher first), then position or a seeded key drawn for every position.
    #[allow(clippy::too_many_arguments)]
    fn k_best(
        &mut self,
        k: usize,
        screen: Screen,
        random_ties: bool,
        ranks: &[u32],
        m: &[Vec<f64>],
        w: &[usize],
        quality: &[QualityBound],
    ) -> Vec<usize> {
        let n = ranks.len();
        let mut kept: Vec<usize> = (0..n)
            .filter(|&p| passes(screen, p, m, w, quality))
            .collect();
        if kept.len() <= k {
            return kept;
        }
        let keys: Vec<f64> = if random_ties {
            (0..n)
                .map(|_| (self.rng.next() >> 11) as f64 * (1.0 / (1u64 << 53) as f64))
                .collect()
        } else {
            (0..n).map(|p| p as f64).collect()
        };
        kept.sort_by(|&a, &b| {
            ranks[a]
                .cmp(&ranks[b])
                .then_with(|| {
                    m.iter()
                        .map(|col| col[b].total_cmp(&col[a]))
                        .find(|o| o.is_ne())
                        .unwrap_or(std::cmp::Ordering::Equal)
                })
                .then(keys[a].total_cmp(&keys[b]))
                .then(a.cmp(&b))
        });
        kept.truncate(k);
        kept.sort_unstable();
        kept
    }

    fn take(&mut self, take: Take, ranks: &[u32]) -> Vec<usize> {
        let n = ranks.len();
        match take {
            Take::TakeBest {
                n: TakeCount::AllTied,
                ..
            } => (0..n).filter(|&p| ranks[p] == 0).collect(),
            Take::TakeBest {
                n: TakeCount::One,
                random_ties,
            } => {
                let tied: Vec<usize> = (0..n).filter(|&p| ranks[p] == 0).collect();
                let k = if random_ties {
                    self.rng.below(tied.len() as u64) as usize
                } else {
                    0
                };
                tied.get(k).copied().into_iter().collect()
            }
            Take::EliminateWorst {
                n: EliminateCount::AllTied,
                force_take,
                ..
            } => {
                let worst = ranks.iter().copied().max().unwrap_or(0);
                if worst == 0 {
                    if force_take {
                        (0..n).collect()
                    } else {
                        Vec::new()
                    }
                } else {
                    (0..n).filter(|&p| ranks[p] != worst).collect()
                }
            }
            Take::EliminateWorst {
                n: EliminateCount::Worst(count),
                random_ties,
                force_take,
            } => {
                let count = count as usize;
                if count >= n {
                    return if force_take {
                        (0..n).collect()
                    } else {
                        Vec::new()
                    };
                }
                // Worst first; among equal ranks the later position first, or the earlier in a
                // seeded shuffle.
                let mut order: Vec<usize> = (0..n).collect();
                if random_ties {
                    let mut shuffled: Vec<usize> = (0..n).collect();
                    self.rng.shuffle(&mut shuffled);
                    let mut key = vec![0usize; n];
                    for (k, &p) in shuffled.iter().enumerate() {
                        key[p] = k;
                    }
                    order.sort_by(|&a, &b| ranks[b].cmp(&ranks[a]).then(key[a].cmp(&key[b])));
                } else {
                    order.sort_by(|&a, &b| ranks[b].cmp(&ranks[a]).then(b.cmp(&a)));
                }
                let removed: Vec<usize> = order[..count].to_vec();
                (0..n).filter(|p| !removed.contains(p)).collect()
            }
            other => panic!("the reference does not know {other:?}"),
        }
    }
}

/// What TAKE produced: a host component's positions, or a built-in step to run.
enum Taking {
    Host(Vec<usize>),
    Builtin(Take),
}

fn aggregate(
    agg: Aggregate,
    m: &[Vec<f64>],
    n: usize,
    weights: &[f64],
    validities: &[Option<f64>],
) -> Vec<Vec<f64>> {
    let row = |i: usize| -> Vec<f64> { m.iter().map(|col| col[i]).collect() };
    let one = |f: &dyn Fn(&[f64]) -> f64| vec![(0..n).map(|i| f(&row(i))).collect::<Vec<f64>>()];
    match agg {
        Aggregate::Identity => m.to_vec(),
        Aggregate::Boolean(BoolOp::And) => one(&|r| {
            if r.iter().all(|v| *v != 0.0) {
                1.0
            } else {
                0.0
            }
        }),
        Aggregate::Boolean(BoolOp::Or) => one(&|r| {
            if r.iter().any(|v| *v != 0.0) {
                1.0
            } else {
                0.0
            }
        }),
        Aggregate::Signed(SignedPolicy::Tallying) => {
            one(&|r| r.iter().filter(|v| **v > 0.0).count() as f64)
        }
        Aggregate::Signed(SignedPolicy::Dawes) => one(&|r| {
            let pos = r.iter().filter(|v| **v > 0.0).count() as f64;
            pos - (r.len() as f64 - pos)
        }),
        Aggregate::Sum {
            weighted,
            normalize,
        } => {
            let w: Vec<f64> = (0..m.len())
                .map(|j| if weighted { weights[j] } else { 1.0 })
                .collect();
            // Each column min-max to [0, 1] (a constant column to 0), computed on halves when
            // its range overflows.
            let columns: Vec<Vec<f64>> = m
                .iter()
                .map(|col| {
                    if !normalize {
                        return col.clone();
                    }
                    let lo = col.iter().copied().fold(f64::INFINITY, f64::min);
                    let hi = col.iter().copied().fold(f64::NEG_INFINITY, f64::max);
                    if hi <= lo {
                        return vec![0.0; col.len()];
                    }
                    col.iter()
                        .map(|&v| {
                            if (hi - lo).is_finite() {
                                (v - lo) / (hi - lo)
                            } else {
                                (v / 2.0 - lo / 2.0) / (hi / 2.0 - lo / 2.0)
                            }
                        })
                        .collect()
                })
                .collect();
            let sums = (0..n)
                .map(|i| {
                    let terms: Vec<(f64, f64)> =
                        (0..m.len()).map(|j| (w[j], columns[j][i])).collect();
                    // In column order; when that leaves the finite range, the same sum with an
                    // unbounded exponent, saturated.
                    let naive = terms.iter().fold(0.0, |acc, (w, v)| acc + w * v);
                    if naive.is_finite() {
                        naive
                    } else {
                        unbounded_dot(&terms)
                    }
                })
                .collect();
            vec![sums]
        }
        // Franklin's rule and log-odds: `sum` weighted by the validities (0.5 without one), or
        // by their log-odds, clamped to [1e-6, 1 - 1e-6].
        Aggregate::Franklin | Aggregate::LogOdds => {
            let derived: Vec<f64> = validities
                .iter()
                .map(|v| {
                    let v = v.unwrap_or(0.5);
                    if agg == Aggregate::LogOdds {
                        let v = v.clamp(1e-6, 1.0 - 1e-6);
                        (v / (1.0 - v)).ln()
                    } else {
                        v
                    }
                })
                .collect();
            let sum = Aggregate::Sum {
                weighted: true,
                normalize: false,
            };
            aggregate(sum, m, n, &derived, validities)
        }
        Aggregate::Topsis => vec![topsis(m, n, weights)],
        other => panic!("the reference does not know {other:?}"),
    }
}

/// TOPSIS closeness as semantics §4 computes it: weights scaled by the largest magnitude,
/// each column by its largest magnitude before its norm is taken.
fn topsis(m: &[Vec<f64>], n: usize, weights: &[f64]) -> Vec<f64> {
    let w_max = weights.iter().fold(0.0f64, |a, w| a.max(w.abs()));
    let mut plus = vec![0.0f64; n];
    let mut minus = vec![0.0f64; n];
    for (col, &weight) in m.iter().zip(weights) {
        let w = if w_max > 0.0 { weight / w_max } else { 0.0 };
        let x_max = col.iter().fold(0.0f64, |a, x| a.max(x.abs()));
        if x_max == 0.0 || w == 0.0 {
            continue;
        }
        let norm = col.iter().map(|x| (x / x_max).powi(2)).sum::<f64>().sqrt();
        let v: Vec<f64> = col.iter().map(|x| w * (x / x_max) / norm).collect();
        let best = v.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        let worst = v.iter().copied().fold(f64::INFINITY, f64::min);
        for i in 0..n {
            plus[i] += (v[i] - best).powi(2);
            minus[i] += (v[i] - worst).powi(2);
        }
    }
    (0..n)
        .map(|i| {
            let (p, q) = (plus[i].sqrt(), minus[i].sqrt());
            if p + q > 0.0 { q / (p + q) } else { 0.0 }
        })
        .collect()
}

// ---- host components, for both sides ---------------------------------------------------------

/// How a test host component misbehaves: not at all, by returning an error, or by writing
/// something its slot or its declared guarantees forbid.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Fault {
    None,
    Error,
    Bad,
}

fn fault_of(params: &[(String, Value)]) -> Fault {
    match params.iter().find(|(n, _)| n == "fault").map(|(_, v)| v) {
        Some(Value::Symbol(s)) if s == "error" => Fault::Error,
        Some(Value::Symbol(s)) if s == "bad" => Fault::Bad,
        _ => Fault::None,
    }
}

/// Whether every index is below `bound` and none repeats.
fn distinct_below(values: &[usize], bound: usize) -> bool {
    let mut seen = vec![false; bound];
    values
        .iter()
        .all(|&v| v < bound && !std::mem::replace(&mut seen[v], true))
}

/// UPDATE_ALTERNATIVES: every alternative the previous choice did not hold, in gap order
/// (bad: one past the last alternative as well).
fn host_alternatives(
    alternatives: usize,
    previous: &[usize],
    fault: Fault,
) -> Result<Vec<usize>, ()> {
    if fault == Fault::Error {
        return Err(());
    }
    let mut out: Vec<usize> = (0..alternatives)
        .filter(|a| !previous.contains(a))
        .collect();
    if fault == Fault::Bad {
        out.push(alternatives);
    }
    Ok(out)
}

/// UPDATE_CUES: the previous working set plus the unused cue of the highest index (bad: the
/// first cue of the new set twice).
fn host_cues(
    cues: usize,
    previous: &[usize],
    used: &[bool],
    fault: Fault,
) -> Result<Vec<usize>, ()> {
    if fault == Fault::Error {
        return Err(());
    }
    let mut out = previous.to_vec();
    out.extend((0..cues).rev().find(|&j| !used[j]));
    if fault == Fault::Bad && !out.is_empty() {
        out.push(out[0]);
    }
    Ok(out)
}

/// AGGREGATE: one measure, each row's largest assessment (bad: NaN for the first row).
fn host_aggregate(m: &[Vec<f64>], n: usize, fault: Fault) -> Result<Vec<f64>, ()> {
    if fault == Fault::Error {
        return Err(());
    }
    let mut out: Vec<f64> = (0..n)
        .map(|i| m.iter().map(|col| col[i]).fold(f64::NEG_INFINITY, f64::max))
        .collect();
    if fault == Fault::Bad {
        out[0] = f64::NAN;
    }
    Ok(out)
}

/// ORDER: dense ranks by the first measure, the lowest best (bad: the first rank out of
/// range).
fn host_order(e0: &[f64], fault: Fault) -> Result<Vec<u32>, ()> {
    if fault == Fault::Error {
        return Err(());
    }
    let mut out: Vec<u32> = e0
        .iter()
        .map(|&x| {
            let mut lower: Vec<f64> = e0.iter().copied().filter(|&y| y < x).collect();
            lower.sort_by(f64::total_cmp);
            lower.dedup_by(|a, b| a == b);
            lower.len() as u32
        })
        .collect();
    if fault == Fault::Bad {
        out[0] = e0.len() as u32;
    }
    Ok(out)
}

/// TAKE: the positions of rank 0 or 1 (bad: in reverse order, or one past the end when
/// there is only one).
fn host_take(ranks: &[u32], fault: Fault) -> Result<Vec<usize>, ()> {
    if fault == Fault::Error {
        return Err(());
    }
    let mut out: Vec<usize> = (0..ranks.len()).filter(|&p| ranks[p] <= 1).collect();
    if fault == Fault::Bad {
        if out.len() >= 2 {
            out.reverse();
        } else {
            out.push(ranks.len());
        }
    }
    Ok(out)
}

/// ACCEPT: a choice of odd size, or any choice from the third iteration on (bad: every
/// choice).
fn host_accept(size: usize, iteration: u32, fault: Fault) -> Result<bool, ()> {
    match fault {
        Fault::Error => Err(()),
        Fault::Bad => Ok(true),
        Fault::None => Ok(size % 2 == 1 || iteration >= 3),
    }
}

fn order_ranks(order: Order, e: &[Vec<f64>], n: usize) -> Vec<u32> {
    let k = e.len();
    let at = |i: usize, a: usize| e[a][i];
    let sign = |x: f64| (x > 0.0) as i64 - (x < 0.0) as i64;
    let net = |i: usize, j: usize| (0..k).map(|a| sign(at(i, a) - at(j, a))).sum::<i64>();
    let conf = |i: usize, j: usize| (0..k).filter(|&a| at(i, a) > at(j, a)).count();
    match order {
        Order::Condorcet(CondorcetPolicy::Copeland) => {
            let scores: Vec<f64> = (0..n)
                .map(|i| {
                    (0..n)
                        .filter(|&j| j != i)
                        .map(|j| sign(net(i, j) as f64) as f64)
                        .sum()
                })
                .collect();
            dense_by_score(&scores)
        }
        Order::Condorcet(policy) => {
            let mut winner = 0;
            for i in 1..n {
                let replaces = if policy == CondorcetPolicy::ConfirmingDimensions {
                    conf(i, winner) > conf(winner, i)
                } else {
                    net(i, winner) > 0
                };
                if replaces {
                    winner = i;
                }
            }
            (0..n).map(|i| u32::from(i != winner)).collect()
        }
        Order::Lexicographic => {
            let compare = |i: usize, j: usize| {
                (0..k)
                    .map(|a| cmp(at(i, a), at(j, a)))
                    .find(|o| o.is_ne())
                    .unwrap_or(std::cmp::Ordering::Equal)
            };
            dense_from(
                n,
                |j, i| compare(j, i).is_gt(),
                |a, b| compare(a, b).is_eq(),
            )
        }
        Order::Dominating {
            strict,
            policy: DominatingPolicy::MajorityRule,
        } => {
            let scores: Vec<f64> = (0..n)
                .map(|i| {
                    (0..k)
                        .filter(|&a| {
                            let max = (0..n).map(|j| at(j, a)).fold(f64::NEG_INFINITY, f64::max);
                            let attaining = (0..n).filter(|&j| at(j, a) == max).count();
                            at(i, a) == max && (!strict || attaining == 1)
                        })
                        .count() as f64
                })
                .collect();
            dense_by_score(&scores)
        }
        Order::Dominating {
            strict,
            policy: DominatingPolicy::ParetoFronts,
        } => {
            let dominates = |i: usize, j: usize| {
                if strict {
                    (0..k).all(|a| at(i, a) > at(j, a))
                } else {
                    (0..k).all(|a| at(i, a) >= at(j, a)) && (0..k).any(|a| at(i, a) > at(j, a))
                }
            };
            // Peel non-dominated fronts.
            let mut front = vec![u32::MAX; n];
            let mut level = 0;
            while front.contains(&u32::MAX) {
                let layer: Vec<usize> = (0..n)
                    .filter(|&i| front[i] == u32::MAX)
                    .filter(|&i| !(0..n).any(|j| front[j] == u32::MAX && dominates(j, i)))
                    .collect();
                for i in layer {
                    front[i] = level;
                }
                level += 1;
            }
            front
        }
        other => panic!("the reference does not know {other:?}"),
    }
}

// ---- random problems and assemblies ------------------------------------------------------------

/// Values with many ties, signed zeros, and the edges of the finite range.
const VALUES: [f64; 16] = [
    0.0,
    -0.0,
    1.0,
    -1.0,
    0.5,
    2.0,
    1.0,
    0.0,
    f64::MAX,
    -f64::MAX,
    1e308,
    -1e308,
    1e-308,
    5e-324,
    -5e-324,
    f64::MIN_POSITIVE,
];
const WEIGHTS: [f64; 8] = [1.0, 2.0, 0.5, -1.0, 0.0, 1e10, 1e300, -f64::MAX];
const VALIDITIES: [Option<f64>; 7] = [
    None,
    Some(0.3),
    Some(0.5),
    Some(0.6),
    Some(0.6),
    Some(0.8),
    Some(1.0),
];

fn value(g: &mut Gen) -> f64 {
    if g.chance(30) {
        g.below(5) as f64 - 2.0
    } else {
        g.pick(&VALUES)
    }
}

fn limit(g: &mut Gen, max: u32) -> Limit {
    if g.chance(50) {
        Limit::Unlimited
    } else {
        Limit::AtMost(1 + g.below(u64::from(max)) as u32)
    }
}

/// A random assembly from both libraries; `take_the_best` names the meta-decision its
/// UPDATE_CUES runs, if any. With `hosts`, each slot but ASSESS is sometimes a host
/// component, whose spec is pushed onto `hosts`.
fn steps(
    g: &mut Gen,
    take_the_best: Option<SubProgramId>,
    mut hosts: Option<&mut Vec<HostSpec>>,
) -> [Step; 7] {
    let update_alternatives = if g.chance(20) {
        UpdateAlternatives::KeepUntaken {
            capacity: limit(g, 4),
        }
    } else {
        UpdateAlternatives::Keep {
            policy: g.pick(&[KeepPolicy::All, KeepPolicy::Taken, KeepPolicy::None]),
            capacity: limit(g, 4),
        }
    };
    let update_cues = match take_the_best {
        Some(decision) => UpdateCues::TakeTheBest { decision },
        None if g.chance(50) => UpdateCues::FetchOrdered {
            order: g.pick(&[CueOrder::Validity, CueOrder::Random, CueOrder::Last]),
            reuse: g.chance(50),
            iter_add: limit(g, 3),
        },
        None => UpdateCues::Fetch {
            reuse: g.chance(50),
            iter_add: limit(g, 3),
        },
    };
    let mut aggregates = vec![
        Aggregate::Identity,
        Aggregate::Boolean(BoolOp::And),
        Aggregate::Boolean(BoolOp::Or),
        Aggregate::Signed(SignedPolicy::Tallying),
        Aggregate::Signed(SignedPolicy::Dawes),
        Aggregate::Franklin,
        Aggregate::LogOdds,
        Aggregate::Topsis,
    ];
    for weighted in [false, true] {
        for normalize in [false, true] {
            aggregates.push(Aggregate::Sum {
                weighted,
                normalize,
            });
        }
    }
    let mut orders = vec![
        Order::Condorcet(CondorcetPolicy::Copeland),
        Order::Condorcet(CondorcetPolicy::SequentialMajority),
        Order::Condorcet(CondorcetPolicy::ConfirmingDimensions),
        Order::Lexicographic,
    ];
    for strict in [false, true] {
        for policy in [
            DominatingPolicy::MajorityRule,
            DominatingPolicy::ParetoFronts,
        ] {
            orders.push(Order::Dominating { strict, policy });
        }
    }
    let screens = [Screen::None, Screen::Conjunctive, Screen::Disjunctive];
    let take = if g.chance(15) {
        Take::KBest {
            k: g.below(4) as u32,
            screen: g.pick(&screens),
            random_ties: g.chance(50),
        }
    } else if g.chance(8) {
        Take::Screen(g.pick(&screens[1..]))
    } else if g.chance(10) {
        Take::EliminateByAspects
    } else if g.chance(40) {
        Take::TakeBest {
            n: g.pick(&[TakeCount::One, TakeCount::AllTied]),
            random_ties: g.chance(50),
        }
    } else {
        Take::EliminateWorst {
            n: if g.chance(50) {
                EliminateCount::AllTied
            } else {
                EliminateCount::Worst(1 + g.below(4) as u32)
            },
            random_ties: g.chance(50),
            force_take: g.chance(60),
        }
    };
    let accept = match g.below(4) {
        0 => Accept::Always,
        1 => Accept::Satisficing,
        2 => Accept::Thresholds {
            rel: g.pick(&[SizeRel::Eq, SizeRel::Leq, SizeRel::Geq]),
            n: g.below(4) as u32,
        },
        _ => Accept::Size {
            rel: g.pick(&[
                SizeRel::Eq,
                SizeRel::Neq,
                SizeRel::Lt,
                SizeRel::Leq,
                SizeRel::Gt,
                SizeRel::Geq,
            ]),
            n: g.below(5) as u32,
        },
    };
    let mut steps = [
        Step::UpdateAlternatives(update_alternatives),
        Step::UpdateCues(update_cues),
        Step::Assess(Assess::AllCues),
        Step::Aggregate(g.pick(&aggregates)),
        Step::Order(g.pick(&orders)),
        Step::Take(take),
        Step::Accept(accept),
    ];
    if let Some(hosts) = hosts.as_mut() {
        let slots = [
            (0, HostSlot::UpdateAlternatives, "h_alternatives"),
            (1, HostSlot::UpdateCues, "h_cues"),
            (3, HostSlot::Aggregate, "h_aggregate"),
            (4, HostSlot::Order, "h_order"),
            (5, HostSlot::Take, "h_take"),
            (6, HostSlot::Accept, "h_accept"),
        ];
        for (k, slot, id) in slots {
            if (k == 1 && take_the_best.is_some()) || !g.chance(6) {
                continue;
            }
            let fault = g.pick(&["none", "none", "none", "none", "error", "bad"]);
            let chooses = matches!(slot, HostSlot::Take | HostSlot::Accept);
            // Sizes {1}, >= 1, <= 2, or no size guarantee.
            let sizes = match g.below(4) {
                0 if chooses => Some(Sizes { low: 0b10, high: 0 }),
                1 if chooses => Some(Sizes {
                    low: !1,
                    high: u64::MAX,
                }),
                2 if chooses => Some(Sizes {
                    low: 0b111,
                    high: 0,
                }),
                _ => None,
            };
            steps[k] = Step::Host(HostStep {
                slot,
                index: hosts.len() as u32,
            });
            hosts.push(HostSpec {
                id: id.into(),
                slot,
                params: vec![("fault".into(), Value::Symbol(fault.into()))],
                sizes,
                enforces_quality: slot == HostSlot::Accept && g.chance(50),
            });
        }
    }
    steps
}

/// Whether position `p` passes a screen: the thresholds on the assessed values, a threshold on
/// a cue outside W holding for no one; with no thresholds every screen passes everyone.
fn passes(screen: Screen, p: usize, m: &[Vec<f64>], w: &[usize], quality: &[QualityBound]) -> bool {
    let holds = |q: &QualityBound| {
        w.iter()
            .position(|&j| j == q.cue as usize)
            .is_some_and(|col| {
                let v = m[col][p];
                match q.rel {
                    QualityRel::Above => v > q.value,
                    QualityRel::AtLeast => v >= q.value,
                    QualityRel::Below => v < q.value,
                    QualityRel::AtMost => v <= q.value,
                }
            })
    };
    match screen {
        Screen::None => true,
        _ if quality.is_empty() => true,
        Screen::Conjunctive => quality.iter().all(holds),
        Screen::Disjunctive => quality.iter().any(holds),
    }
}

fn quality(g: &mut Gen, cues: usize) -> Vec<QualityBound> {
    (0..g.below(3))
        .map(|_| QualityBound {
            cue: g.below(cues as u64) as u32,
            rel: g.pick(&[
                QualityRel::Above,
                QualityRel::AtLeast,
                QualityRel::Below,
                QualityRel::AtMost,
            ]),
            value: if g.chance(50) {
                g.below(5) as f64 - 2.0
            } else {
                g.pick(&VALUES)
            },
        })
        .collect()
}

/// A random problem: the program and its cues.
fn problem(g: &mut Gen) -> (Program, Vec<RefCue>) {
    let alternatives = if g.chance(3) {
        0
    } else {
        1 + g.below(6) as usize
    };
    let cue_count = 1 + g.below(4) as usize;
    let mut cues = Vec::new();
    let mut specs = Vec::new();
    for j in 0..cue_count {
        let cue = if g.chance(15) {
            RefCue::Position
        } else {
            let mut table: Vec<f64> = (0..alternatives).map(|_| value(g)).collect();
            if g.chance(4) && alternatives > 0 {
                let a = g.below(alternatives as u64) as usize;
                table[a] = g.pick(&[f64::NAN, f64::INFINITY]);
            }
            RefCue::Table(table)
        };
        cues.push(cue);
        specs.push(CueSpec {
            name: format!("/c{j}"),
            validity: g.pick(&VALIDITIES),
            weight: g.pick(&WEIGHTS),
            meta: None,
        });
    }
    let nested = g.chance(30);
    let mut hosts = Vec::new();
    let entry = SubProgram {
        name: "entry".into(),
        gap: GapSpec {
            alternatives: AlternativesSpec::Named(
                (0..alternatives).map(|i| format!("a{i}")).collect(),
            ),
            quality: quality(g, cue_count),
            cues: specs,
        },
        states: SubProgram::loop_of(steps(
            g,
            nested.then_some(SubProgramId(1)),
            Some(&mut hosts),
        )),
        start: StateId(0),
        max_iterations: 1 + g.below(8) as u32,
    };
    let mut subprograms = vec![entry];
    if nested {
        subprograms.push(SubProgram {
            name: "meta".into(),
            gap: GapSpec {
                alternatives: AlternativesSpec::ParentCues,
                cues: vec![CueSpec {
                    name: "/validity".into(),
                    validity: None,
                    weight: g.pick(&WEIGHTS),
                    meta: Some(MetaCueKind::Validity),
                }],
                quality: quality(g, 1),
            },
            states: SubProgram::loop_of(steps(g, None, None)),
            start: StateId(0),
            max_iterations: 1 + g.below(4) as u32,
        });
    }
    let needed = u32::from(nested);
    let program = Program {
        format_version: PROGRAM_FORMAT_VERSION,
        entry: SubProgramId(0),
        max_depth: if g.chance(10) { 0 } else { needed },
        components: hosts,
        subprograms,
    };
    program.validate().unwrap();
    (program, cues)
}

// ---- running the engine ------------------------------------------------------------------------

/// Records the entry decision's iterations as the engine reports them.
#[derive(Default)]
struct Recorder {
    log: Vec<Iteration>,
}

impl Observer for Recorder {
    fn event(&mut self, event: Event<'_>) {
        match event {
            Event::Iteration { depth: 0, .. } => self.log.push(Iteration::default()),
            Event::Alternatives {
                depth: 0,
                choice_set,
            } => self.last().c = choice_set.to_vec(),
            Event::Cues {
                depth: 0,
                working_set,
            } => self.last().w = working_set.to_vec(),
            Event::Aggregated {
                depth: 0, matrix, ..
            } => self.last().e = matrix.to_vec(),
            Event::Ordered { depth: 0, ranks } => self.last().ranks = ranks.to_vec(),
            Event::Taken { depth: 0, choice } => self.last().taken = choice.to_vec(),
            Event::Accept { depth: 0, accepted } => self.last().accepted = Some(accepted),
            _ => {}
        }
    }
}

impl Recorder {
    fn last(&mut self) -> &mut Iteration {
        if self.log.is_empty() {
            self.log.push(Iteration::default());
        }
        self.log.last_mut().unwrap()
    }
}

fn engine_reason(r: &RejectReason) -> String {
    match r {
        RejectReason::NoAlternatives => "no_alternatives".into(),
        RejectReason::NoCues => "no_cues".into(),
        RejectReason::IterationLimit => "iteration_limit".into(),
        RejectReason::Repeats => "repeats".into(),
        RejectReason::CueFailed { cue, .. } => format!("cue_failed {cue}"),
        RejectReason::NestingTooDeep => "nesting_too_deep".into(),
        RejectReason::Malformed { message } => format!("malformed {message}"),
        RejectReason::ComponentFailed { component, .. } => format!("component_failed {component}"),
        RejectReason::GuaranteeBroken { component, .. } => format!("guarantee_broken {component}"),
        other => panic!("the reference does not know {other:?}"),
    }
}

/// A problem's cue as the engine's host cue.
struct Host(RefCue);

impl satisfice_engine::Cue for Host {
    fn evaluate(
        &mut self,
        choice: &[u32],
        _: &mut satisfice_engine::Rng,
        out: &mut Vec<f64>,
    ) -> Result<(), CueError> {
        let members: Vec<usize> = choice.iter().map(|&a| a as usize).collect();
        out.extend(self.0.values(&members));
        Ok(())
    }

    // A table's values, and the position cue's, depend only on the choice set.
    fn repeatable(&self) -> bool {
        true
    }
}

/// The test's host components as the engine runs them: each calls the shared function of its
/// slot on what the machine passes in.
struct TestHost;

fn as_usize(v: &[u32]) -> Vec<usize> {
    v.iter().map(|&x| x as usize).collect()
}

fn columns(flat: &[f64], n: usize) -> Vec<Vec<f64>> {
    if n == 0 {
        return Vec::new();
    }
    flat.chunks(n).map(<[f64]>::to_vec).collect()
}

fn host_error(_: ()) -> host::ComponentError {
    host::ComponentError::new("asked to fail")
}

impl host::UpdateAlternatives for TestHost {
    fn update_alternatives(
        &self,
        inputs: &host::Inputs<'_>,
        _: &mut satisfice_engine::Rng,
        out: &mut Vec<u32>,
    ) -> Result<(), host::ComponentError> {
        let alternatives = host_alternatives(
            inputs.alternatives,
            &as_usize(inputs.choice),
            fault_of_inputs(inputs),
        )
        .map_err(host_error)?;
        out.extend(alternatives.iter().map(|&a| a as u32));
        Ok(())
    }
}

impl host::UpdateCues for TestHost {
    fn update_cues(
        &self,
        inputs: &host::Inputs<'_>,
        _: &mut satisfice_engine::Rng,
        out: &mut Vec<u32>,
    ) -> Result<(), host::ComponentError> {
        let cues = host_cues(
            inputs.gap.cues.len(),
            &as_usize(inputs.working_set),
            inputs.used,
            fault_of_inputs(inputs),
        )
        .map_err(host_error)?;
        out.extend(cues.iter().map(|&j| j as u32));
        Ok(())
    }
}

impl host::Aggregate for TestHost {
    fn aggregate(
        &self,
        inputs: &host::Inputs<'_>,
        _: &mut satisfice_engine::Rng,
        out: &mut Vec<f64>,
    ) -> Result<usize, host::ComponentError> {
        let n = inputs.choice_set.len();
        let column = host_aggregate(&columns(inputs.matrix, n), n, fault_of_inputs(inputs))
            .map_err(host_error)?;
        out.extend(column);
        Ok(1)
    }
}

impl host::Order for TestHost {
    fn order(
        &self,
        inputs: &host::Inputs<'_>,
        _: &mut satisfice_engine::Rng,
        out: &mut Vec<u32>,
    ) -> Result<(), host::ComponentError> {
        let n = inputs.choice_set.len();
        let e0 = inputs.evaluation.get(..n).unwrap_or(&[]);
        out.extend(host_order(e0, fault_of_inputs(inputs)).map_err(host_error)?);
        Ok(())
    }
}

impl host::Take for TestHost {
    fn take(
        &self,
        inputs: &host::Inputs<'_>,
        _: &mut satisfice_engine::Rng,
        out: &mut Vec<u32>,
    ) -> Result<(), host::ComponentError> {
        let positions = host_take(inputs.ranks, fault_of_inputs(inputs)).map_err(host_error)?;
        out.extend(positions.iter().map(|&p| p as u32));
        Ok(())
    }
}

impl host::Accept for TestHost {
    fn accept(&self, inputs: &host::Inputs<'_>) -> Result<bool, host::ComponentError> {
        host_accept(
            inputs.choice.len(),
            inputs.iteration,
            fault_of_inputs(inputs),
        )
        .map_err(host_error)
    }
}

fn fault_of_inputs(inputs: &host::Inputs<'_>) -> Fault {
    match inputs.params.symbol("fault") {
        Some("error") => Fault::Error,
        Some("bad") => Fault::Bad,
        _ => Fault::None,
    }
}

fn test_components() -> host::Components {
    let mut c = host::Components::new();
    c.register(
        "h_alternatives",
        host::Component::update_alternatives(TestHost),
    )
    .register("h_cues", host::Component::update_cues(TestHost))
    .register("h_aggregate", host::Component::aggregate(TestHost))
    .register("h_order", host::Component::order(TestHost))
    .register("h_take", host::Component::take(TestHost))
    .register("h_accept", host::Component::accept(TestHost));
    c
}

/// Runs the program once per seed on one machine (so Take-The-Last remembers between runs).
fn run_engine(
    program: &Program,
    cues: &[RefCue],
    seeds: &[u64],
    components: &host::Components,
) -> Vec<(Outcome, Vec<Iteration>)> {
    let mut hosts: Vec<Host> = cues.iter().cloned().map(Host).collect();
    let mut dyn_cues: Vec<&mut dyn satisfice_engine::Cue> = hosts
        .iter_mut()
        .map(|h| h as &mut dyn satisfice_engine::Cue)
        .collect();
    let mut machine = Machine::new();
    let program =
        satisfice_engine::ValidProgram::with_components(program.clone(), components).unwrap();
    let binding = program.bind(program.cue_names()).unwrap();
    seeds
        .iter()
        .map(|&seed| {
            let mut recorder = Recorder::default();
            let d = machine.run_with(
                &program,
                &binding,
                Options::seed(seed),
                &mut dyn_cues,
                &mut recorder,
            );
            (
                Outcome {
                    choice: d.choice.to_vec(),
                    accepted: d.accepted,
                    reason: d.reason.map(engine_reason),
                    iterations: d.iterations,
                    nested_runs: d.nested_runs,
                },
                recorder.log,
            )
        })
        .collect()
}

fn run_reference(
    program: &Program,
    cues: &[RefCue],
    seeds: &[u64],
) -> Vec<(Outcome, Vec<Iteration>)> {
    let alternatives = match &program.subprograms[0].gap.alternatives {
        AlternativesSpec::Named(names) => names.len(),
        _ => panic!("entry decisions name their alternatives here"),
    };
    let mut memory = std::collections::HashMap::new();
    seeds
        .iter()
        .map(|&seed| {
            let mut r = Reference {
                program,
                cues,
                rng: Gen(seed),
                nested_runs: 0,
                log: Vec::new(),
                memory: &mut memory,
            };
            let frame = Frame {
                alternatives,
                validity: Vec::new(),
            };
            let (result, choice, iterations) = r.decide(0, 0, &frame);
            let nested_runs = r.nested_runs;
            let log = std::mem::take(&mut r.log);
            (
                Outcome {
                    choice: choice.iter().map(|&a| a as u32).collect(),
                    accepted: result.is_ok(),
                    reason: result.err().map(|e| e.describe()),
                    iterations,
                    nested_runs,
                },
                log,
            )
        })
        .collect()
}

/// The component a step runs, for the coverage check.
fn label(step: &Step) -> String {
    match step {
        Step::UpdateAlternatives(UpdateAlternatives::Keep { .. }) => "keep".into(),
        Step::UpdateAlternatives(UpdateAlternatives::KeepUntaken { .. }) => "keep_untaken".into(),
        Step::UpdateCues(UpdateCues::Fetch { .. }) => "fetch".into(),
        Step::UpdateCues(UpdateCues::TakeTheBest { .. }) => "take_the_best".into(),
        Step::UpdateCues(UpdateCues::FetchOrdered { order, .. }) => format!("fetch {order:?}"),
        Step::Aggregate(a) => format!("{a:?}")
            .split([' ', '(', '{'])
            .next()
            .unwrap_or("")
            .to_owned(),
        Step::Order(o) => format!("{o:?}")
            .split([' ', '(', '{'])
            .next()
            .unwrap_or("")
            .to_owned(),
        Step::Take(t) => format!("{t:?}")
            .split([' ', '(', '{'])
            .next()
            .unwrap_or("")
            .to_owned(),
        Step::Accept(a) => format!("{a:?}")
            .split([' ', '(', '{'])
            .next()
            .unwrap_or("")
            .to_owned(),
        Step::Host(h) => format!("host {:?}", h.slot),
        other => format!("{other:?}"),
    }
}

#[test]
fn the_engine_agrees_with_the_reference_on_random_problems_and_assemblies() {
    let cases: u64 = std::env::var("SATISFICE_DIFFERENTIAL_CASES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(20_000);
    let mut g = Gen(0x5A71_5F1C_E000_0010);
    let mut seen_reasons = std::collections::BTreeSet::new();
    let mut seen_steps = std::collections::BTreeMap::<String, u64>::new();
    let mut accepted = 0u64;
    let components = test_components();
    for case in 0..cases {
        let (program, cues) = problem(&mut g);
        // Two runs on one machine: Take-The-Last's second run starts from what the first
        // remembered.
        let seeds = [g.next(), g.next()];
        let engine = run_engine(&program, &cues, &seeds, &components);
        let reference = run_reference(&program, &cues, &seeds);
        assert_eq!(
            engine,
            reference,
            "case {case} (seeds {seeds:?}): engine (left) and reference (right) differ\nprogram: {}\ncues: {cues:?}",
            program.to_json().unwrap()
        );
        for sub in &program.subprograms {
            for state in &sub.states {
                *seen_steps.entry(label(&state.step)).or_default() += 1;
            }
        }
        for (outcome, _) in &engine {
            accepted += u64::from(outcome.accepted);
            seen_reasons.insert(
                outcome
                    .reason
                    .clone()
                    .map(|r| r.split(' ').next().unwrap_or("").to_owned()),
            );
        }
    }
    // Every component of both libraries and a host component in every slot but ASSESS ran
    // in a good number of cases.
    let rare: Vec<_> = seen_steps
        .iter()
        .filter(|(_, n)| **n < cases / 200)
        .collect();
    assert!(rare.is_empty(), "components seldom drawn: {rare:?}");
    let expected_steps = [
        "keep",
        "keep_untaken",
        "fetch",
        "take_the_best",
        "fetch Validity",
        "fetch Random",
        "fetch Last",
        "Assess(AllCues)",
        "Identity",
        "Boolean",
        "Signed",
        "Sum",
        "Franklin",
        "LogOdds",
        "Topsis",
        "Condorcet",
        "Lexicographic",
        "Dominating",
        "TakeBest",
        "EliminateWorst",
        "EliminateByAspects",
        "KBest",
        "Screen",
        "Always",
        "Satisficing",
        "Size",
        "Thresholds",
        "host UpdateAlternatives",
        "host UpdateCues",
        "host Aggregate",
        "host Order",
        "host Take",
        "host Accept",
    ];
    let drawn: Vec<&str> = seen_steps.keys().map(String::as_str).collect();
    let mut expected_steps = expected_steps.to_vec();
    expected_steps.sort_unstable();
    assert_eq!(drawn, expected_steps);
    // The cases reach every outcome: accepted, and each rejection the problems can cause.
    let expected: std::collections::BTreeSet<Option<String>> = [
        None,
        Some("no_alternatives"),
        Some("no_cues"),
        Some("iteration_limit"),
        Some("repeats"),
        Some("cue_failed"),
        Some("nesting_too_deep"),
        Some("component_failed"),
        Some("guarantee_broken"),
    ]
    .into_iter()
    .map(|r| r.map(str::to_owned))
    .collect();
    assert_eq!(seen_reasons, expected);
    assert!(
        accepted > cases / 5,
        "only {accepted} of {} runs accepted",
        2 * cases
    );
}

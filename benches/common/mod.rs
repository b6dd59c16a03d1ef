//! The paper's three decisions, three ways, for the benchmarks: as engine programs (compiled
//! from the shipped manifests), written by hand in plain Rust (the practical floor), and as
//! bonsai-bt behaviour trees whose leaves call the engine's component functions (what tree
//! ticking costs). All three read the same facts of the paper's test world.

#![allow(dead_code, reason = "each bench uses some of these")]
#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::panic,
    reason = "benchmark set-up fails loudly"
)]

use satisfice::compiler::Catalog;
use satisfice::engine::components::{self, Scratch};
use satisfice::engine::program::{
    Accept, Aggregate, CondorcetPolicy, DominatingPolicy, EliminateCount, KeepPolicy, Limit, Order,
    SignedPolicy, SizeRel, Step, Take, TakeCount, UpdateCues,
};
use satisfice::engine::{Binding, Cue, CueError, Rng, ValidProgram};

/// The objects' facts: /visited, /in_doorway, /is_book (the paper's test world).
pub const OBJ_VISITED: [f64; 6] = [1.0, 1.0, 0.0, 0.0, 1.0, 1.0];
pub const OBJ_DOORWAY: [f64; 6] = [-1.0, -1.0, 1.0, 1.0, 1.0, 1.0];
pub const OBJ_BOOK: [f64; 6] = [0.8, -0.8, -2.0, 0.6, 0.6, 0.6];
/// The rooms' facts: /visited, /habits, /doorway_status.
pub const ROOM_VISITED: [f64; 4] = [1.0; 4];
pub const ROOM_HABITS: [f64; 4] = [0.0, 1.0, 1.0, 0.0];
pub const ROOM_DOORWAY: [f64; 4] = [0.5; 4];
/// The room cues' validities, in gap order.
pub const VALIDITY: [f64; 4] = [0.8, 0.7, 0.6, 0.6];

/// `/distance`: −10·u per alternative, from the run's generator.
pub struct Distance;

impl Cue for Distance {
    #[inline]
    fn evaluate(
        &mut self,
        choice: &[u32],
        rng: &mut Rng,
        out: &mut Vec<f64>,
    ) -> Result<(), CueError> {
        out.extend(choice.iter().map(|_| -10.0 * rng.next_f64()));
        Ok(())
    }
}

/// A cue reading a fixed table.
pub struct Table(pub &'static [f64]);

impl Cue for Table {
    // The tables are constants of the paper's world, all finite.
    fn always_finite(&self) -> bool {
        true
    }

    #[inline]
    fn evaluate(
        &mut self,
        choice: &[u32],
        _: &mut Rng,
        out: &mut Vec<f64>,
    ) -> Result<(), CueError> {
        out.extend(choice.iter().map(|&a| self.0[a as usize]));
        Ok(())
    }
}

/// The paper world's cues, owned, to pass to a run in the order the benches bind them:
/// [`OBJECT_CUES`] (the distance first) or [`ROOM_CUES`] (the distance last).
pub struct WorldCues {
    distance: Distance,
    tables: [Table; 3],
    distance_first: bool,
}

impl WorldCues {
    /// The objects' cues, in [`OBJECT_CUES`] order.
    pub fn objects() -> WorldCues {
        WorldCues {
            distance: Distance,
            tables: [Table(&OBJ_VISITED), Table(&OBJ_DOORWAY), Table(&OBJ_BOOK)],
            distance_first: true,
        }
    }

    /// The rooms' cues, in [`ROOM_CUES`] order.
    pub fn rooms() -> WorldCues {
        WorldCues {
            distance: Distance,
            tables: [
                Table(&ROOM_VISITED),
                Table(&ROOM_HABITS),
                Table(&ROOM_DOORWAY),
            ],
            distance_first: false,
        }
    }

    /// The cues as a run takes them.
    pub fn as_dyn(&mut self) -> [&mut dyn Cue; 4] {
        let [a, b, c] = &mut self.tables;
        if self.distance_first {
            [&mut self.distance, a, b, c]
        } else {
            [a, b, c, &mut self.distance]
        }
    }
}

/// The world's cues for generated modules: cue `j` of the gap is `as_dyn()[j]` (the benches
/// pass them in gap order), called statically.
impl satisfice_engine::aot::Cues for WorldCues {
    #[inline]
    fn evaluate(
        &mut self,
        cue: usize,
        choice: &[u32],
        rng: &mut Rng,
        out: &mut Vec<f64>,
    ) -> Result<(), CueError> {
        let table = if self.distance_first {
            cue.checked_sub(1)
        } else {
            (cue < 3).then_some(cue)
        };
        match table.and_then(|t| self.tables.get_mut(t)) {
            Some(t) => t.evaluate(choice, rng, out),
            None if cue < 4 => self.distance.evaluate(choice, rng, out),
            None => Err(CueError::new("no such cue")),
        }
    }

    #[inline]
    fn always_finite(&self, cue: usize) -> bool {
        if self.distance_first {
            cue != 0
        } else {
            cue < 3
        }
    }
}

/// The programs the benches run compiled ahead of time (`benches/generated/`, written by
/// `tests/generated.rs`; `benches/aot.rs` includes them), by file name.
pub fn generated_programs() -> [(&'static str, ValidProgram); 4] {
    let (objects, room, fixed) = programs();
    [
        ("objects", objects.program),
        ("room", room.program.clone()),
        ("fixed_room", fixed.program),
        ("one_room", one_room(&room.program)),
    ]
}

/// Decide-On-Room with one room: take-the-best's meta-decision runs once, inside a minimal
/// caller (the `take_the_best` bench).
pub fn one_room(room: &ValidProgram) -> ValidProgram {
    let mut one_room = room.program().clone();
    one_room.subprograms[0].gap.alternatives =
        satisfice::engine::program::AlternativesSpec::Named(vec!["bedroom".into()]);
    ValidProgram::new(one_room).unwrap()
}

/// The object cues by name, in the order the benches pass them.
pub const OBJECT_CUES: [&str; 4] = ["/distance", "/visited", "/in_doorway", "/is_book"];
/// The room cues by name, in the order the benches pass them.
pub const ROOM_CUES: [&str; 4] = ["/visited", "/habits", "/doorway_status", "/distance"];

/// A program and the benches' cues bound to it.
pub struct Ready {
    pub program: ValidProgram,
    pub cues: Binding,
}

impl Ready {
    fn new(program: ValidProgram, names: [&str; 4]) -> Ready {
        let cues = program.bind(names).unwrap();
        Ready { program, cues }
    }
}

/// The shipped decisions, compiled: (objects, room with take-the-best, room with a fixed cue
/// order).
pub fn programs() -> (Ready, Ready, Ready) {
    let catalog = Catalog::shipped().unwrap();
    let objects = catalog.compile("decide_on_objects").unwrap().program;
    let room = catalog.compile("decide_on_room").unwrap().program;
    // The form a behaviour-tree version takes: cues in a fixed order (by validity), one per
    // iteration, instead of a take-the-best meta-decision.
    let mut fixed = room.program().clone();
    fixed.subprograms.truncate(1);
    fixed.max_depth = 0;
    fixed.subprograms[0].states[1].step = Step::UpdateCues(UpdateCues::Fetch {
        reuse: false,
        iter_add: Limit::AtMost(1),
    });
    let fixed = ValidProgram::new(fixed).unwrap();
    (
        Ready::new(objects, OBJECT_CUES),
        Ready::new(room, ROOM_CUES),
        Ready::new(fixed, ROOM_CUES),
    )
}

/// Copeland ranking as a host component: the engine's own `condorcet` through the host path
/// (one dynamic call, the machine's checks), to measure what a host step costs.
pub struct HostCopeland;

thread_local! {
    static SCRATCH: std::cell::RefCell<Scratch> = std::cell::RefCell::new(Scratch::default());
}

impl satisfice::engine::host::Order for HostCopeland {
    fn order(
        &self,
        inputs: &satisfice::engine::Inputs<'_>,
        _rng: &mut Rng,
        out: &mut Vec<u32>,
    ) -> Result<(), satisfice::engine::ComponentError> {
        SCRATCH.with(|s| {
            components::order(
                Order::Condorcet(CondorcetPolicy::Copeland),
                inputs.evaluation,
                inputs.choice_set.len(),
                inputs.evaluation_columns,
                out,
                &mut s.borrow_mut(),
            );
        });
        Ok(())
    }
}

/// Decide-On-Objects with its ORDER step (Copeland) run as a host component.
pub fn objects_with_host_order() -> Ready {
    use satisfice::engine::program::{HostSlot, HostSpec, HostStep};
    let catalog = Catalog::shipped().unwrap();
    let mut program = catalog
        .compile("decide_on_objects")
        .unwrap()
        .program
        .into_program();
    program.components.push(HostSpec {
        id: "host_copeland".into(),
        slot: HostSlot::Order,
        params: vec![],
        sizes: None,
        enforces_quality: false,
    });
    program.subprograms[0].states[4].step = Step::Host(HostStep {
        slot: HostSlot::Order,
        index: 0,
    });
    let mut registry = satisfice::engine::Components::new();
    registry.register(
        "host_copeland",
        satisfice::engine::Component::order(HostCopeland),
    );
    let program = ValidProgram::with_components(program, &registry).unwrap();
    Ready::new(program, OBJECT_CUES)
}

// ---- hand-written -----------------------------------------------------------------------------

/// Reusable buffers of the hand-written decisions.
#[derive(Default)]
pub struct Hand {
    alive: Vec<bool>,
    values: Vec<f64>,
    chosen: Vec<u32>,
    /// The cues the last room decision looked at, in order.
    pub cues_used: Vec<usize>,
}

impl Hand {
    /// Decide-On-Objects by hand: Dawes scores, all tied for best.
    pub fn objects(&mut self, rng: &mut Rng) -> &[u32] {
        self.values.clear();
        for i in 0..6 {
            let distance = -10.0 * rng.next_f64();
            let mut score = 0.0;
            for v in [distance, OBJ_VISITED[i], OBJ_DOORWAY[i], OBJ_BOOK[i]] {
                score += if v > 0.0 { 1.0 } else { -1.0 };
            }
            self.values.push(score);
        }
        let best = self
            .values
            .iter()
            .copied()
            .fold(f64::NEG_INFINITY, f64::max);
        self.chosen.clear();
        self.chosen
            .extend((0..6u32).filter(|&i| self.values[i as usize] == best));
        &self.chosen
    }

    /// Take-The-Best by hand: the most valid unused cue at or above 0.5, ties at random.
    pub fn take_the_best(used: &[bool; 4], rng: &mut Rng) -> Option<usize> {
        let mut best = f64::NEG_INFINITY;
        let mut tied = 0u64;
        for (j, &v) in VALIDITY.iter().enumerate() {
            if used[j] {
                continue;
            }
            if v > best {
                best = v;
                tied = 1;
            } else if v == best {
                tied += 1;
            }
        }
        if tied == 0 || best < 0.5 {
            return None;
        }
        let mut pick = rng.below(tied);
        for (j, &v) in VALIDITY.iter().enumerate() {
            if !used[j] && v == best {
                if pick == 0 {
                    return Some(j);
                }
                pick -= 1;
            }
        }
        None
    }

    fn room_cue(cue: usize, room: usize, rng: &mut Rng) -> f64 {
        match cue {
            0 => ROOM_VISITED[room],
            1 => ROOM_HABITS[room],
            2 => ROOM_DOORWAY[room],
            _ => -10.0 * rng.next_f64(),
        }
    }

    /// Decide-On-Room by hand: one cue per iteration (by take-the-best, or in validity order
    /// when `fixed`), eliminate all tied for worst unless all tie, until one room is left.
    pub fn room(&mut self, rng: &mut Rng, fixed: bool) -> Option<u32> {
        self.rooms(rng, fixed, 4)
    }

    /// The room decision of the take-the-best bench, by hand: the same loop over a gap of one
    /// room, so one take-the-best choice, one assessment and an accepted choice.
    pub fn one_room(&mut self, rng: &mut Rng) -> Option<u32> {
        self.rooms(rng, false, 1)
    }

    /// The room decision over the first `count` rooms.
    fn rooms(&mut self, rng: &mut Rng, fixed: bool, count: usize) -> Option<u32> {
        self.alive.clear();
        self.alive.resize(count, true);
        self.cues_used.clear();
        let mut used = [false; 4];
        for _ in 0..16 {
            let cue = if fixed {
                used.iter().position(|u| !u)?
            } else {
                Hand::take_the_best(&used, rng)?
            };
            used[cue] = true;
            self.cues_used.push(cue);
            self.values.clear();
            for room in 0..count {
                let v = if self.alive[room] {
                    Hand::room_cue(cue, room, rng)
                } else {
                    f64::NAN
                };
                self.values.push(v);
            }
            let live = || (0..count).filter(|&r| self.alive[r]);
            let worst = live().map(|r| self.values[r]).fold(f64::INFINITY, f64::min);
            let best = live()
                .map(|r| self.values[r])
                .fold(f64::NEG_INFINITY, f64::max);
            if worst < best {
                for r in 0..count {
                    if self.alive[r] && self.values[r] == worst {
                        self.alive[r] = false;
                    }
                }
            }
            let mut left = (0..count as u32).filter(|&r| self.alive[r as usize]);
            if let (Some(only), None) = (left.next(), left.next()) {
                return Some(only);
            }
        }
        None
    }
}

// ---- bonsai-bt --------------------------------------------------------------------------------

/// A leaf of the behaviour tree: one component step.
#[derive(Clone, Copy, Debug)]
pub enum Leaf {
    /// UPDATE_ALTERNATIVES.
    UpdateAlternatives(KeepPolicy),
    /// UPDATE_CUES: fetch.
    Fetch { reuse: bool, iter_add: usize },
    /// ASSESS.
    Assess,
    /// AGGREGATE.
    Aggregate(Aggregate),
    /// ORDER.
    Order(Order),
    /// TAKE.
    Take(Take),
    /// ACCEPT.
    Accept(Accept),
}

/// The blackboard the leaves share: the decision's buffers and its cue tables.
pub struct Board {
    pub cues: Vec<Box<dyn Cue>>,
    pub alternatives: usize,
    pub rng: Rng,
    pub c: Vec<u32>,
    pub c_prev: Vec<u32>,
    pub next_unfetched: usize,
    pub w: Vec<u32>,
    pub w_prev: Vec<u32>,
    pub used: Vec<bool>,
    pub m: Vec<f64>,
    pub e: Vec<f64>,
    pub e_cols: usize,
    pub ranks: Vec<u32>,
    pub taken_pos: Vec<u32>,
    pub taken: Vec<u32>,
    pub out: Vec<f64>,
    pub weights: Vec<f64>,
    pub scratch: Scratch,
}

impl Board {
    pub fn new(alternatives: usize, cues: Vec<Box<dyn Cue>>) -> Board {
        Board {
            used: vec![false; cues.len()],
            cues,
            alternatives,
            rng: Rng::new(0),
            c: Vec::new(),
            c_prev: Vec::new(),
            next_unfetched: 0,
            w: Vec::new(),
            w_prev: Vec::new(),
            m: Vec::new(),
            e: Vec::new(),
            e_cols: 0,
            ranks: Vec::new(),
            taken_pos: Vec::new(),
            taken: Vec::new(),
            out: Vec::new(),
            weights: Vec::new(),
            scratch: Scratch::default(),
        }
    }

    /// Starts a new decision.
    pub fn reset(&mut self, seed: u64) {
        self.rng = Rng::new(seed);
        self.c.clear();
        self.taken.clear();
        self.next_unfetched = 0;
        self.w.clear();
        self.used.iter_mut().for_each(|u| *u = false);
    }

    /// Runs one leaf: Success, or Failure when a set is empty or ACCEPT says no.
    pub fn leaf(&mut self, leaf: Leaf) -> bonsai_bt::Status {
        use bonsai_bt::Status::{Failure, Success};
        let n = self.c.len();
        match leaf {
            Leaf::UpdateAlternatives(policy) => {
                // As the machine does: copy the previous set only when `keep all` reads it
                // (swapping would leave a buffer without capacity every other run).
                let prev: &[u32] = if policy == KeepPolicy::All {
                    self.c_prev.clear();
                    self.c_prev.extend_from_slice(&self.c);
                    &self.c_prev
                } else {
                    &[]
                };
                components::keep(
                    policy,
                    usize::MAX,
                    prev,
                    &self.taken,
                    &mut self.next_unfetched,
                    self.alternatives,
                    &mut self.c,
                );
                if self.c.is_empty() { Failure } else { Success }
            }
            Leaf::Fetch { reuse, iter_add } => {
                let prev: &[u32] = if reuse {
                    self.w_prev.clear();
                    self.w_prev.extend_from_slice(&self.w);
                    &self.w_prev
                } else {
                    &[]
                };
                components::fetch(reuse, iter_add, prev, &mut self.used, &mut self.w);
                if self.w.is_empty() { Failure } else { Success }
            }
            Leaf::Assess => {
                self.m.clear();
                self.weights.clear();
                for &j in &self.w {
                    self.out.clear();
                    if self.cues[j as usize]
                        .evaluate(&self.c, &mut self.rng, &mut self.out)
                        .is_err()
                    {
                        return Failure;
                    }
                    self.m.extend_from_slice(&self.out);
                    self.weights.push(1.0);
                }
                Success
            }
            Leaf::Aggregate(a) => {
                self.e_cols = components::aggregate(
                    a,
                    &self.m,
                    n,
                    &self.weights,
                    &mut self.e,
                    &mut self.scratch,
                );
                Success
            }
            Leaf::Order(o) => {
                components::order(
                    o,
                    &self.e,
                    n,
                    self.e_cols,
                    &mut self.ranks,
                    &mut self.scratch,
                );
                Success
            }
            Leaf::Take(t) => {
                components::take(
                    t,
                    &self.ranks,
                    &mut self.rng,
                    &mut self.taken_pos,
                    &mut self.scratch,
                );
                self.taken.clear();
                self.taken
                    .extend(self.taken_pos.iter().map(|&p| self.c[p as usize]));
                Success
            }
            Leaf::Accept(a) => {
                if components::accept(a, &self.taken_pos, &self.m, n, &self.w, &[]) {
                    Success
                } else {
                    Failure
                }
            }
        }
    }
}

/// A behaviour tree for one decision: a sequence of the seven leaves, ticked until it
/// succeeds (accepted) or the iteration limit; a failed tick is an iteration that did not
/// accept, after which the tree is reset, as a retry decorator would.
pub struct Tree {
    bt: bonsai_bt::BT<Leaf, Board>,
}

impl Tree {
    pub fn new(leaves: [Leaf; 7], board: Board) -> Tree {
        let seq = bonsai_bt::Sequence(leaves.iter().map(|l| bonsai_bt::Action(*l)).collect());
        Tree {
            bt: bonsai_bt::BT::new(seq, board),
        }
    }

    /// Runs the decision: the choice, or `None` when rejected.
    pub fn run(&mut self, seed: u64, max_iterations: u32) -> Option<usize> {
        self.bt.blackboard_mut().reset(seed);
        let event: bonsai_bt::Event = bonsai_bt::UpdateArgs { dt: 0.0 }.into();
        for _ in 0..max_iterations {
            self.bt.reset_bt();
            let status = self.bt.tick(&event, &mut |args, board: &mut Board| {
                (board.leaf(*args.action), args.dt)
            });
            match status {
                Some((bonsai_bt::Status::Success, _)) => {
                    return Some(self.bt.blackboard().taken.len());
                }
                Some((bonsai_bt::Status::Failure, _)) => {
                    let board = self.bt.blackboard();
                    // An empty set ends the decision; a rejected choice starts another iteration.
                    if board.c.is_empty() || board.w.is_empty() {
                        return None;
                    }
                }
                _ => return None,
            }
        }
        None
    }

    /// The last choice.
    pub fn choice(&self) -> &[u32] {
        &self.bt.blackboard().taken
    }
}

/// Decide-On-Objects as a tree.
pub fn objects_tree() -> Tree {
    let cues: Vec<Box<dyn Cue>> = vec![
        Box::new(Distance),
        Box::new(Table(&OBJ_VISITED)),
        Box::new(Table(&OBJ_DOORWAY)),
        Box::new(Table(&OBJ_BOOK)),
    ];
    Tree::new(
        [
            Leaf::UpdateAlternatives(KeepPolicy::None),
            Leaf::Fetch {
                reuse: false,
                iter_add: usize::MAX,
            },
            Leaf::Assess,
            Leaf::Aggregate(Aggregate::Signed(SignedPolicy::Dawes)),
            Leaf::Order(Order::Condorcet(CondorcetPolicy::Copeland)),
            Leaf::Take(Take::TakeBest {
                n: TakeCount::AllTied,
                random_ties: false,
            }),
            Leaf::Accept(Accept::Always),
        ],
        Board::new(6, cues),
    )
}

/// Decide-On-Room with a fixed cue order, as a tree.
pub fn room_tree() -> Tree {
    let cues: Vec<Box<dyn Cue>> = vec![
        Box::new(Table(&ROOM_VISITED)),
        Box::new(Table(&ROOM_HABITS)),
        Box::new(Table(&ROOM_DOORWAY)),
        Box::new(Distance),
    ];
    Tree::new(
        [
            Leaf::UpdateAlternatives(KeepPolicy::Taken),
            Leaf::Fetch {
                reuse: false,
                iter_add: 1,
            },
            Leaf::Assess,
            Leaf::Aggregate(Aggregate::Identity),
            Leaf::Order(Order::Dominating {
                strict: false,
                policy: DominatingPolicy::MajorityRule,
            }),
            Leaf::Take(Take::EliminateWorst {
                n: EliminateCount::AllTied,
                random_ties: false,
                force_take: true,
            }),
            Leaf::Accept(Accept::Size {
                rel: SizeRel::Eq,
                n: 1,
            }),
        ],
        Board::new(4, cues),
    )
}

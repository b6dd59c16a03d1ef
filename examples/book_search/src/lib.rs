//! The paper's book-search robot, embedding satisfice the way a user would.
//!
//! A domestic robot looks for a book in a four-room apartment (`shared/design/scenario.md`).
//! Its world model is plain Rust ([`World`]); its cues are host cues over that world; its three
//! decisions come from the shipped manifests (`heuristics/decisions/`, built into the binary)
//! at start-up: Decide-On-Objects is compiled as written, Decide-On-Room is assembled at run
//! time through [`Catalog::assemble`] from its gap and open heuristic, and both call nothing but
//! the public API. [`Robot::mission`] searches the apartment; [`Robot::experiment`] repeats the
//! paper's evaluation and measures it.
//!
//! This crate is the `book_search` example: its binary (`cargo run --release -p
//! satisfice-book-search -- --book kitchen`) runs the experiment and a mission, and
//! `satisfice demo` runs the same code as a dependency.
//!
//! ```
//! use satisfice_book_search::{Robot, World};
//!
//! let mut robot = Robot::new()?;
//! let mission = robot.mission(World::paper(Some("kitchen")), 7);
//! assert_eq!(
//!     mission.found,
//!     Some(("kitchen".to_owned(), "object_5".to_owned()))
//! );
//! # Ok::<(), satisfice_book_search::RobotError>(())
//! ```

use std::time::{Duration, Instant};

use satisfice_compiler::Catalog;
use satisfice_compiler::manifest::{
    Alternatives, AlternativesFrom, AlternativesSource, Gap, Heuristic,
};
use satisfice_engine::{
    Binding, Cue, CueError, Event, Machine, Observer, Options, Rng, ValidProgram,
};

/// Why the robot could not start or finish its experiment.
#[derive(Debug)]
pub enum RobotError {
    /// The shipped manifests did not check.
    Manifests(satisfice_compiler::check::CheckError),
    /// The shipped manifests lack a decision the robot needs.
    MissingDecision(&'static str),
    /// A decision could not be compiled or assembled.
    Assemble(Box<satisfice_compiler::AssembleError>),
    /// The robot's cues do not fit a decision's gap.
    Bind(satisfice_engine::BindError),
    /// The paper's world lacks something the experiment needs.
    World(&'static str),
    /// Decide-On-Room was rejected in the experiment, which the paper's world never causes.
    Rejected {
        /// The trial's seed.
        seed: u64,
    },
}

impl std::fmt::Display for RobotError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            RobotError::Manifests(_) => f.write_str("the shipped manifests do not check"),
            RobotError::MissingDecision(d) => write!(f, "the shipped manifests have no `{d}`"),
            RobotError::Assemble(_) => f.write_str("a decision could not be assembled"),
            RobotError::Bind(_) => f.write_str("the robot's cues do not fit a decision"),
            RobotError::World(what) => write!(f, "the paper's world has no {what}"),
            RobotError::Rejected { seed } => {
                write!(f, "Decide-On-Room was rejected for seed {seed}")
            }
        }
    }
}

impl std::error::Error for RobotError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match self {
            RobotError::Manifests(e) => Some(e),
            RobotError::Assemble(e) => Some(e.as_ref()),
            RobotError::Bind(e) => Some(e),
            _ => None,
        }
    }
}

/// The robot's room cues, by name, in the order it passes them to every run.
const ROOM_CUES: [&str; 4] = ["/visited", "/habits", "/doorway_status", "/distance"];

/// The robot's object cues, by name, in the order it passes them to every run.
const OBJECT_CUES: [&str; 4] = ["/distance", "/visited", "/in_doorway", "/is_book"];

/// The rooms of the paper's apartment, in gap order.
pub const ROOMS: [&str; 4] = ["office", "bedroom", "living_room", "kitchen"];

/// What the robot knows about an object.
#[derive(Clone, Debug, PartialEq)]
pub struct Object {
    /// Its name.
    pub name: String,
    /// Whether it lies in a doorway.
    pub in_doorway: bool,
    /// Whether the robot inspected it before.
    pub visited: bool,
    /// The book detector's confidence, if it saw the object.
    pub book_confidence: Option<f64>,
}

/// What the robot knows about a room.
#[derive(Clone, Debug, PartialEq)]
pub struct Room {
    /// Its name.
    pub name: String,
    /// Whether the robot searched it before.
    pub visited: bool,
    /// Its doorway: open, blocked, or unknown (`None`).
    pub doorway_open: Option<bool>,
    /// The objects in it.
    pub objects: Vec<Object>,
}

/// The robot's world model, and where the book really is.
#[derive(Clone, Debug, PartialEq)]
pub struct World {
    /// The rooms, in the order the decisions list them.
    pub rooms: Vec<Room>,
    /// Doorways between rooms.
    pub doorways: Vec<(String, String)>,
    /// Clean tableware was found (points to the bedroom).
    pub clean_tableware: bool,
    /// Dirty tableware was found (points to the living room).
    pub dirty_tableware: bool,
    /// The book: `(room, object)`, or nowhere.
    pub book: Option<(String, String)>,
}

impl World {
    /// The paper's test world: object_1 and object_2 in a doorway, object_3 and object_4
    /// visited, book confidences 0.8, 0.2, 0.0, 0.6, 0.6, 0.6, both kinds of tableware found,
    /// no room visited, no doorway state known. Every room holds these six objects; the book,
    /// when there is one, is `object_5` of `book_room`.
    pub fn paper(book_room: Option<&str>) -> World {
        let confidences = [0.8, 0.2, 0.0, 0.6, 0.6, 0.6];
        let objects: Vec<Object> = (0..6)
            .map(|i| Object {
                name: format!("object_{}", i + 1),
                in_doorway: i < 2,
                visited: i == 2 || i == 3,
                book_confidence: Some(confidences[i]),
            })
            .collect();
        World {
            rooms: ROOMS
                .iter()
                .map(|r| Room {
                    name: (*r).to_owned(),
                    visited: false,
                    doorway_open: None,
                    objects: objects.clone(),
                })
                .collect(),
            doorways: [
                ("kitchen", "bedroom"),
                ("kitchen", "living_room"),
                ("bedroom", "office"),
                ("office", "living_room"),
            ]
            .iter()
            .map(|(a, b)| ((*a).to_owned(), (*b).to_owned()))
            .collect(),
            clean_tableware: true,
            dirty_tableware: true,
            book: book_room.map(|r| (r.to_owned(), "object_5".to_owned())),
        }
    }
}

// ---- cues over the world ------------------------------------------------------------------

/// `/distance`: −10·u, u uniform in [0, 1), drawn afresh at each assessment (the prototype's
/// stand-in for path length).
struct Distance;

impl Cue for Distance {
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

/// A cue computed from one room's facts.
struct RoomCue<'w> {
    world: &'w World,
    value: fn(&World, &Room) -> f64,
}

impl Cue for RoomCue<'_> {
    fn evaluate(
        &mut self,
        choice: &[u32],
        _rng: &mut Rng,
        out: &mut Vec<f64>,
    ) -> Result<(), CueError> {
        for &a in choice {
            let room = self
                .world
                .rooms
                .get(a as usize)
                .ok_or_else(|| CueError::new(format!("no room {a}")))?;
            out.push((self.value)(self.world, room));
        }
        Ok(())
    }
}

/// A cue computed from one object's facts.
struct ObjectCue<'w> {
    objects: &'w [Object],
    value: fn(&Object) -> f64,
}

impl Cue for ObjectCue<'_> {
    fn evaluate(
        &mut self,
        choice: &[u32],
        _rng: &mut Rng,
        out: &mut Vec<f64>,
    ) -> Result<(), CueError> {
        for &a in choice {
            let object = self
                .objects
                .get(a as usize)
                .ok_or_else(|| CueError::new(format!("no object {a}")))?;
            out.push((self.value)(object));
        }
        Ok(())
    }
}

/// `/visited` on rooms: 0 if visited, else 1.
fn room_visited(_: &World, r: &Room) -> f64 {
    if r.visited { 0.0 } else { 1.0 }
}

/// `/habits`: the bedroom if clean tableware was found, the living room if dirty tableware
/// was, the office unless both were; otherwise 0.
fn habits(w: &World, r: &Room) -> f64 {
    let hit = match r.name.as_str() {
        "bedroom" => w.clean_tableware,
        "living_room" => w.dirty_tableware,
        "office" => !(w.clean_tableware && w.dirty_tableware),
        _ => false,
    };
    if hit { 1.0 } else { 0.0 }
}

/// `/doorway_status`: 0 blocked, 1 open, 0.5 unknown.
fn doorway_status(_: &World, r: &Room) -> f64 {
    match r.doorway_open {
        Some(true) => 1.0,
        Some(false) => 0.0,
        None => 0.5,
    }
}

/// `/visited` on objects.
fn object_visited(o: &Object) -> f64 {
    if o.visited { 0.0 } else { 1.0 }
}

/// `/in_doorway`: −1 in a doorway, else 1.
fn in_doorway(o: &Object) -> f64 {
    if o.in_doorway { -1.0 } else { 1.0 }
}

/// `/is_book`: confidence 0 → −2, below 0.5 → −1 + c, else c; unknown → 0.
fn is_book(o: &Object) -> f64 {
    match o.book_confidence {
        None => 0.0,
        Some(0.0) => -2.0,
        Some(c) if c < 0.5 => -1.0 + c,
        Some(c) => c,
    }
}

// ---- the robot ----------------------------------------------------------------------------

/// Watches a room decision: the cue each iteration used, and the time spent in
/// take-the-best.
#[derive(Default)]
struct RoomWatch {
    cues: Vec<Vec<u32>>,
    nested_since: Option<Instant>,
    nested_time: Duration,
    nested_iterations: u64,
}

impl Observer for RoomWatch {
    fn event(&mut self, event: Event<'_>) {
        match event {
            Event::Cues {
                depth: 0,
                working_set,
            } => self.cues.push(working_set.to_vec()),
            Event::Start { depth: 1, .. } => self.nested_since = Some(Instant::now()),
            Event::Finish {
                depth: 1,
                iterations,
                ..
            } => {
                if let Some(t) = self.nested_since.take() {
                    self.nested_time += t.elapsed();
                }
                self.nested_iterations += u64::from(iterations);
            }
            _ => {}
        }
    }
}

/// One room decision.
#[derive(Clone, Debug, PartialEq)]
pub struct RoomChoice {
    /// The room chosen, if the decision was accepted.
    pub room: Option<String>,
    /// Iterations.
    pub iterations: u32,
    /// Take-the-best runs.
    pub nested_runs: u32,
    /// The cues each iteration used, by name.
    pub cues: Vec<Vec<String>>,
    /// Why it was rejected, if it was.
    pub reason: Option<String>,
}

/// One object decision.
#[derive(Clone, Debug, PartialEq)]
pub struct ObjectChoice {
    /// The objects to inspect, in order.
    pub objects: Vec<String>,
    /// Whether the decision was accepted.
    pub accepted: bool,
}

/// The robot: its decisions, compiled or assembled once, and a machine to run them.
pub struct Robot {
    catalog: Catalog,
    room_gap: Gap,
    room_heuristic: Heuristic,
    room: ValidProgram,
    room_cues: Binding,
    objects: ValidProgram,
    objects_cues: Binding,
    machine: Machine,
    /// How long assembling Decide-On-Room at start-up took.
    pub assembly_time: Duration,
}

impl Robot {
    /// Starts the robot: checks the shipped manifests, compiles Decide-On-Objects and
    /// assembles Decide-On-Room at run time.
    pub fn new() -> Result<Robot, RobotError> {
        let catalog = Catalog::shipped().map_err(RobotError::Manifests)?;
        let room = catalog
            .decision("decide_on_room")
            .ok_or(RobotError::MissingDecision("decide_on_room"))?;
        let (room_gap, room_heuristic) = (room.gap.clone(), room.heuristic.clone());
        // Objects differ from room to room: the robot passes their number at run time.
        let objects_decl = catalog
            .decision("decide_on_objects")
            .ok_or(RobotError::MissingDecision("decide_on_objects"))?;
        let mut objects_gap = objects_decl.gap.clone();
        objects_gap.alternatives = Alternatives::From(AlternativesSource {
            from: AlternativesFrom::Host,
        });
        let objects = catalog
            .assemble("decide_on_objects", &objects_gap, &objects_decl.heuristic)
            .map_err(|e| RobotError::Assemble(Box::new(e)))?;
        let started = Instant::now();
        let room_program = catalog
            .assemble("decide_on_room", &room_gap, &room_heuristic)
            .map_err(|e| RobotError::Assemble(Box::new(e)))?;
        let assembly_time = started.elapsed();
        let room_cues = room_program.bind(ROOM_CUES).map_err(RobotError::Bind)?;
        let objects_cues = objects.bind(OBJECT_CUES).map_err(RobotError::Bind)?;
        Ok(Robot {
            catalog,
            room_gap,
            room_heuristic,
            room: room_program,
            room_cues,
            objects,
            objects_cues,
            machine: Machine::new(),
            assembly_time,
        })
    }

    /// Assembles Decide-On-Room again, as the paper did before every decision; returns the
    /// time it took.
    pub fn reassemble_room(&mut self) -> Result<Duration, RobotError> {
        let started = Instant::now();
        let program = self
            .catalog
            .assemble("decide_on_room", &self.room_gap, &self.room_heuristic)
            .map_err(|e| RobotError::Assemble(Box::new(e)))?;
        let took = started.elapsed();
        self.room_cues = program.bind(ROOM_CUES).map_err(RobotError::Bind)?;
        self.room = program;
        Ok(took)
    }

    fn room_cue_names(&self) -> Vec<String> {
        self.room_gap.cues.iter().map(|c| c.id.clone()).collect()
    }

    fn run_room<O: Observer>(
        &mut self,
        world: &World,
        seed: u64,
        observer: &mut O,
    ) -> satisfice_engine::OwnedDecision {
        let mut visited = RoomCue {
            world,
            value: room_visited,
        };
        let mut habit = RoomCue {
            world,
            value: habits,
        };
        let mut doorway = RoomCue {
            world,
            value: doorway_status,
        };
        let mut distance = Distance;
        let mut cues: [&mut dyn Cue; 4] = [&mut visited, &mut habit, &mut doorway, &mut distance];
        let options = Options {
            seed,
            alternatives: None,
        };
        self.machine
            .run_with(&self.room, &self.room_cues, options, &mut cues, observer)
            .owned()
    }

    /// Decides the room to search next.
    pub fn decide_room(&mut self, world: &World, seed: u64) -> RoomChoice {
        let mut watch = RoomWatch::default();
        let d = self.run_room(world, seed, &mut watch);
        let names = self.room_cue_names();
        RoomChoice {
            room: if d.accepted {
                d.choice
                    .first()
                    .and_then(|&i| world.rooms.get(i as usize))
                    .map(|r| r.name.clone())
            } else {
                None
            },
            iterations: d.iterations,
            nested_runs: d.nested_runs,
            cues: watch
                .cues
                .iter()
                .map(|w| {
                    w.iter()
                        .filter_map(|&j| names.get(j as usize).cloned())
                        .collect()
                })
                .collect(),
            reason: d.reason.map(|r| r.to_string()),
        }
    }

    fn run_objects(&mut self, room: &Room, seed: u64) -> satisfice_engine::OwnedDecision {
        let objects = room.objects.as_slice();
        let mut distance = Distance;
        let mut visited = ObjectCue {
            objects,
            value: object_visited,
        };
        let mut doorway = ObjectCue {
            objects,
            value: in_doorway,
        };
        let mut book = ObjectCue {
            objects,
            value: is_book,
        };
        let mut cues: [&mut dyn Cue; 4] = [&mut distance, &mut visited, &mut doorway, &mut book];
        let options = Options {
            seed,
            alternatives: Some(objects.len()),
        };
        self.machine
            .run_with(
                &self.objects,
                &self.objects_cues,
                options,
                &mut cues,
                &mut satisfice_engine::NoObserver,
            )
            .owned()
    }

    /// Decides which objects of a room to inspect.
    pub fn decide_objects(&mut self, room: &Room, seed: u64) -> ObjectChoice {
        let d = self.run_objects(room, seed);
        ObjectChoice {
            objects: d
                .choice
                .iter()
                .filter_map(|&i| room.objects.get(i as usize).map(|o| o.name.clone()))
                .collect(),
            accepted: d.accepted,
        }
    }

    /// Searches the apartment for the book: decide a room, go there, decide which objects to
    /// inspect, inspect them in order, stop when the book is found, otherwise decide the next
    /// room. Ends when the book is found, every room has been searched, or a decision fails.
    pub fn mission(&mut self, mut world: World, seed: u64) -> Mission {
        let mut steps = Vec::new();
        let mut found = None;
        let mut visited = Vec::new();
        let mut rng = Rng::new(seed);
        while found.is_none() && world.rooms.iter().any(|r| !r.visited) {
            let choice = self.decide_room(&world, rng.next_u64());
            let Some(name) = choice.room.clone() else {
                steps.push(Step::RoomRejected(choice));
                break;
            };
            let Some(index) = world.rooms.iter().position(|r| r.name == name) else {
                break;
            };
            steps.push(Step::Room(choice));
            world.rooms[index].visited = true;
            visited.push(name.clone());
            let objects = self.decide_objects(&world.rooms[index], rng.next_u64());
            steps.push(Step::Objects {
                room: name.clone(),
                choice: objects.clone(),
            });
            for object in &objects.objects {
                let is_book = world
                    .book
                    .as_ref()
                    .is_some_and(|(r, o)| *r == name && o == object);
                if let Some(o) = world.rooms[index]
                    .objects
                    .iter_mut()
                    .find(|o| o.name == *object)
                {
                    o.visited = true;
                }
                steps.push(Step::Inspect {
                    room: name.clone(),
                    object: object.clone(),
                    is_book,
                });
                if is_book {
                    found = Some((name.clone(), object.clone()));
                    break;
                }
            }
        }
        Mission {
            visited,
            found,
            steps,
        }
    }

    /// Runs the paper's experiment: `trials` runs of Decide-On-Room (with its take-the-best
    /// meta-decisions) and Decide-On-Objects on the paper's test world, seeds `seed`,
    /// `seed + 1`, ... Every figure is measured. `progress` is called after each trial.
    pub fn experiment(
        &mut self,
        trials: usize,
        seed: u64,
        mut progress: impl FnMut(usize),
    ) -> Result<Experiment, RobotError> {
        let world = World::paper(None);
        let room = world
            .rooms
            .get(1)
            .cloned()
            .ok_or(RobotError::World("bedroom"))?;
        let mut e = Experiment {
            trials,
            room_iterations: Vec::with_capacity(trials),
            ..Experiment::default()
        };
        for trial in 0..trials {
            let seed = seed.wrapping_add(trial as u64);
            e.assembly += self.reassemble_room()?;
            let mut watch = RoomWatch::default();
            let d = self.run_room(&world, seed, &mut watch);
            if !d.accepted {
                return Err(RobotError::Rejected { seed });
            }
            e.room_iterations.push(d.iterations);
            e.ttb_runs += u64::from(d.nested_runs);
            e.ttb_iterations += watch.nested_iterations;
            e.ttb_time += watch.nested_time;
            // Time the same decision repeated, so the clock's resolution does not matter.
            let started = Instant::now();
            for _ in 0..REPEATS {
                let _ = self.run_room(&world, seed, &mut satisfice_engine::NoObserver);
            }
            e.room_run += started.elapsed() / REPEATS;
            let objects = self.run_objects(&room, seed);
            e.objects_iterations += u64::from(objects.iterations);
            let choice: Vec<String> = objects
                .choice
                .iter()
                .filter_map(|&i| room.objects.get(i as usize).map(|o| o.name.clone()))
                .collect();
            match e.objects_choices.iter_mut().find(|(c, _)| *c == choice) {
                Some((_, count)) => *count += 1,
                None => e.objects_choices.push((choice, 1)),
            }
            let started = Instant::now();
            for _ in 0..REPEATS {
                let _ = self.run_objects(&room, seed);
            }
            e.objects_run += started.elapsed() / REPEATS;
            progress(trial + 1);
        }
        Ok(e)
    }
}

/// How often each timed decision is repeated.
const REPEATS: u32 = 200;

/// One step of a mission.
#[derive(Clone, Debug, PartialEq)]
pub enum Step {
    /// Decide-On-Room chose a room.
    Room(RoomChoice),
    /// Decide-On-Room was rejected.
    RoomRejected(RoomChoice),
    /// Decide-On-Objects chose objects in a room.
    Objects {
        /// The room.
        room: String,
        /// The decision.
        choice: ObjectChoice,
    },
    /// An object was inspected.
    Inspect {
        /// The room.
        room: String,
        /// The object.
        object: String,
        /// Whether it was the book.
        is_book: bool,
    },
}

/// The account of a mission.
#[derive(Clone, Debug, PartialEq)]
pub struct Mission {
    /// What happened, in order.
    pub steps: Vec<Step>,
    /// Where the book was found.
    pub found: Option<(String, String)>,
    /// The rooms searched, in the order they were searched.
    pub visited: Vec<String>,
}

impl Mission {
    /// The account for people.
    pub fn render(&self) -> String {
        let mut out = String::new();
        let mut n = 0;
        for step in &self.steps {
            match step {
                Step::Room(c) => {
                    n += 1;
                    let cues: Vec<String> = c.cues.iter().map(|w| w.join("+")).collect();
                    out.push_str(&format!(
                        "{n}. Decide-On-Room chose the {} after {} iteration{} (take-the-best picked {})\n",
                        c.room.as_deref().unwrap_or("?"),
                        c.iterations,
                        if c.iterations == 1 { "" } else { "s" },
                        cues.join(", then ")
                    ));
                    out.push_str(&format!(
                        "   go to the {} and mark it searched\n",
                        c.room.as_deref().unwrap_or("?")
                    ));
                }
                Step::RoomRejected(c) => out.push_str(&format!(
                    "Decide-On-Room was rejected after {} iteration(s): {}\n",
                    c.iterations,
                    c.reason.as_deref().unwrap_or("no reason")
                )),
                Step::Objects { choice, .. } => out.push_str(&format!(
                    "   Decide-On-Objects chose {} (Dawes' rule, Copeland ranking, all tied for best)\n",
                    if choice.objects.is_empty() { "nothing".to_owned() } else { choice.objects.join(", ") }
                )),
                Step::Inspect { object, is_book, .. } => out.push_str(&format!(
                    "   inspect {object}: {}\n",
                    if *is_book { "it is the book" } else { "not the book" }
                )),
            }
        }
        match &self.found {
            Some((room, object)) => out.push_str(&format!(
                "found the book: {object} in the {room}, after searching {} room{}\n",
                self.visited.len(),
                if self.visited.len() == 1 { "" } else { "s" }
            )),
            None => out.push_str(&format!(
                "not found: searched every room it could ({}) without finding the book\n",
                self.visited.join(", ")
            )),
        }
        out
    }
}

/// The paper's experiment, measured.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Experiment {
    /// Trials.
    pub trials: usize,
    /// Decide-On-Room's iterations, per trial.
    pub room_iterations: Vec<u32>,
    /// Take-the-best runs in all.
    pub ttb_runs: u64,
    /// Take-the-best iterations in all, over its runs.
    pub ttb_iterations: u64,
    /// Time in take-the-best, summed.
    pub ttb_time: Duration,
    /// Decide-On-Room run time, summed over trials (each the mean of repeats).
    pub room_run: Duration,
    /// Decide-On-Room assembly time, summed over trials.
    pub assembly: Duration,
    /// Decide-On-Objects iterations, summed.
    pub objects_iterations: u64,
    /// Decide-On-Objects run time, summed over trials.
    pub objects_run: Duration,
    /// Decide-On-Objects' choices: each distinct choice and in how many trials it was made,
    /// in order of first appearance.
    pub objects_choices: Vec<(Vec<String>, usize)>,
}

/// One row of the paper's Table 2.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PaperRow {
    /// The heuristic.
    pub heuristic: &'static str,
    /// Trials.
    pub trials: u32,
    /// Mean iterations.
    pub iterations: f64,
    /// Mean total time per decision, ms.
    pub total_ms: f64,
    /// Assembly time, ms (Decide-On-Room only).
    pub assembly_ms: Option<f64>,
    /// Time in the heuristic's components per iteration, ms.
    pub components_ms: f64,
}

/// The paper's Table 2 (ROS 2 + BehaviorTree.CPP + Vampire on an i9-12900H), quoted.
pub const PAPER_TABLE_2: [PaperRow; 3] = [
    PaperRow {
        heuristic: "Decide-On-Room",
        trials: 50,
        iterations: 3.4,
        total_ms: 3690.0,
        assembly_ms: Some(281.0),
        components_ms: 40.0,
    },
    PaperRow {
        heuristic: "Take-The-Best",
        trials: 170,
        iterations: 1.0,
        total_ms: 506.0,
        assembly_ms: None,
        components_ms: 36.0,
    },
    PaperRow {
        heuristic: "Decide-On-Objects",
        trials: 50,
        iterations: 1.0,
        total_ms: 579.0,
        assembly_ms: None,
        components_ms: 66.0,
    },
];

fn micros(d: Duration) -> f64 {
    d.as_secs_f64() * 1e6
}

fn fmt_time(us: f64) -> String {
    if us >= 1000.0 {
        format!("{:.2} ms", us / 1000.0)
    } else {
        format!("{us:.2} µs")
    }
}

impl Experiment {
    /// Mean iterations of Decide-On-Room.
    pub fn mean_room_iterations(&self) -> f64 {
        if self.room_iterations.is_empty() {
            return 0.0;
        }
        f64::from(self.room_iterations.iter().sum::<u32>()) / self.room_iterations.len() as f64
    }

    /// The report, laid out like the paper's Table 2, with the paper's figures and the ratio.
    pub fn render(&self) -> String {
        let n = self.trials.max(1) as f64;
        let room_iter = self.mean_room_iterations();
        let room_run = micros(self.room_run) / n;
        let assembly = micros(self.assembly) / n;
        let room_total = room_run + assembly;
        let ttb_n = self.ttb_runs.max(1) as f64;
        let ttb = micros(self.ttb_time) / ttb_n;
        let ttb_iter = self.ttb_iterations as f64 / ttb_n;
        let objects = micros(self.objects_run) / n;
        let objects_iter = self.objects_iterations as f64 / n;
        let rows = [
            (
                "Decide-On-Room",
                self.trials as u64,
                room_iter,
                room_total,
                Some(assembly),
                room_run / room_iter.max(1.0),
            ),
            (
                "Take-The-Best",
                self.ttb_runs,
                ttb_iter,
                ttb,
                None,
                ttb / ttb_iter.max(1.0),
            ),
            (
                "Decide-On-Objects",
                self.trials as u64,
                objects_iter,
                objects,
                None,
                objects / objects_iter.max(1.0),
            ),
        ];
        let mut out = String::new();
        out.push_str(&format!(
            "The paper's experiment: {} trials on the paper's test world\n\n",
            self.trials
        ));
        out.push_str(&format!(
            "{:<18} {:>6} {:>5} {:>11} {:>11} {:>11} | {:>6} {:>4} {:>8} {:>7} {:>8} {:>9}\n",
            "heuristic",
            "trials",
            "iter",
            "total",
            "assembly",
            "comp./iter",
            "trials",
            "iter",
            "total",
            "asm",
            "comp.",
            "speed-up"
        ));
        for ((name, trials, iter, total, asm, per_iter), paper) in
            rows.iter().zip(PAPER_TABLE_2.iter())
        {
            let speedup = paper.total_ms * 1000.0 / total.max(1e-9);
            out.push_str(&format!(
                "{:<18} {:>6} {:>5.2} {:>11} {:>11} {:>11} | {:>6} {:>4.1} {:>5} ms {:>7} {:>5} ms {:>8.0}x\n",
                name,
                trials,
                iter,
                fmt_time(*total),
                asm.map_or("–".to_owned(), fmt_time),
                fmt_time(*per_iter),
                paper.trials,
                paper.iterations,
                paper.total_ms,
                paper.assembly_ms.map_or("–".to_owned(), |a| format!("{a} ms")),
                paper.components_ms,
                speedup
            ));
        }
        out.push_str("(left: measured here; right of | : the paper's Table 2)\n");
        out.push_str(
            "\ntotal = assembly + run, per decision; comp./iter = run time per iteration (no behaviour\n\
             tree, no messages: component time is all there is). Paper: ROS 2 + BehaviorTree.CPP on\n\
             an i9-12900H; ours: this machine, in-process, each decision timed over repeats.\n",
        );
        out.push_str(&format!(
            "\nDecide-On-Room iterations over {} trials (paper: 3.4 on average, bimodal):\n",
            self.trials
        ));
        let max = self.room_iterations.iter().copied().max().unwrap_or(0);
        let min = self.room_iterations.iter().copied().min().unwrap_or(0);
        for k in min..=max {
            let count = self.room_iterations.iter().filter(|&&i| i == k).count();
            let bar = "#".repeat((count * 40).div_ceil(self.trials.max(1)));
            out.push_str(&format!("  {k} iterations  {count:>5}  {bar}\n"));
        }
        out.push_str(&format!(
            "Take-The-Best ran {} times for {} room decisions (paper: 170 for 50)\n",
            self.ttb_runs, self.trials
        ));
        let choices: Vec<String> = self
            .objects_choices
            .iter()
            .map(|(choice, count)| {
                let chosen = if choice.is_empty() {
                    "nothing".to_owned()
                } else {
                    choice.join(", ")
                };
                format!("{chosen} in {count} of {} trials", self.trials)
            })
            .collect();
        out.push_str(&format!(
            "Decide-On-Objects chose {} (paper: object_5 and object_6)\n",
            if choices.is_empty() {
                "nothing (no trials)".to_owned()
            } else {
                choices.join("; ")
            }
        ));
        out
    }
}

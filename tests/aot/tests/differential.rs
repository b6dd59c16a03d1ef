//! Generated modules against the machine: every sampled program (see `build.rs`) runs on
//! random problems (tables with many ties, signed zeros and huge values, now and then a cue
//! that draws from the run's generator or answers NaN) with several seeds, once through the
//! machine and twice through its generated module (cues as trait objects and as a static
//! type), each on its own state kept across seeds (so Take-The-Last's memory carries over
//! as it does for a host). The decisions must be equal: choice, acceptance, reason,
//! iterations and nested runs.

#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::panic,
    reason = "tests fail by panicking"
)]

use std::collections::BTreeSet;

use satisfice_aot_tests::{CASES, EVERY_STEP, Problem, step_name};
use satisfice_engine::aot::State;
use satisfice_engine::{Cue, CueError, Machine, Options, Rng, TableCue, ValidProgram};

const VALUES: [f64; 10] = [0.0, -0.0, 1.0, 1.0, -1.0, 0.5, 2.0, 0.0, 1e300, -1e300];

/// A cue that draws one of -1, 0, 1 per alternative, as [`Problem`]'s untabled cues do.
struct Drawn;

impl Cue for Drawn {
    fn evaluate(
        &mut self,
        choice: &[u32],
        rng: &mut Rng,
        out: &mut Vec<f64>,
    ) -> Result<(), CueError> {
        out.extend(choice.iter().map(|_| (rng.below(3) as f64) - 1.0));
        Ok(())
    }
}

fn tables(rng: &mut Rng, alternatives: usize, cues: usize) -> Vec<Option<Vec<f64>>> {
    (0..cues)
        .map(|_| match rng.below(16) {
            0 | 1 => None,
            // Now and then a cue answers NaN for one alternative (a cue failure).
            2 => Some(
                (0..alternatives)
                    .map(|a| if a == 0 { f64::NAN } else { 1.0 })
                    .collect(),
            ),
            _ => Some(
                (0..alternatives)
                    .map(|_| VALUES[rng.below(VALUES.len() as u64) as usize])
                    .collect(),
            ),
        })
        .collect()
}

#[test]
fn generated_modules_decide_as_the_machine() {
    let mut rng = Rng::new(0x0D1F_FA07);
    let mut covered = BTreeSet::new();
    let mut rejected = BTreeSet::new();
    for (i, case) in CASES.iter().enumerate() {
        let program = ValidProgram::from_json(case.json).unwrap();
        let entry = &program.subprograms[program.entry.index()];
        covered.extend(entry.states.iter().map(|s| step_name(s.step)));
        let binding = program.bind(program.cue_names()).unwrap();
        let (mut machine, mut dynamic, mut fixed) = (Machine::new(), State::new(), State::new());
        for round in 0..6 {
            let tables = tables(&mut rng, case.alternatives, case.cues);
            let seed = rng.next_u64();
            let mut owned: Vec<Box<dyn Cue>> = tables
                .iter()
                .map(|t| match t {
                    Some(v) => Box::new(TableCue::new(v.clone())) as Box<dyn Cue>,
                    None => Box::new(Drawn),
                })
                .collect();
            let mut cues: Vec<&mut dyn Cue> = owned
                .iter_mut()
                .map(|c| c.as_mut() as &mut dyn Cue)
                .collect();
            let options = Options::seed(seed);
            let expected = machine.run(&program, &binding, &mut cues, seed).owned();
            let through_dyn = (case.run)(&mut dynamic, &mut cues, options).owned();
            let mut problem = Problem {
                tables: tables.clone(),
            };
            let through_static = (case.run_static)(&mut fixed, &mut problem, options).owned();
            let context = || {
                format!(
                    "case {i} ({}), round {round}, seed {seed}\ntables: {tables:?}\nprogram: {}",
                    case.name, case.json
                )
            };
            assert_eq!(through_dyn, expected, "dyn cues: {}", context());
            assert_eq!(through_static, expected, "static cues: {}", context());
            if let Some(r) = &expected.reason {
                rejected.insert(r.code());
            }
        }
    }
    // The sample runs every step of the libraries, and the problems reach the rejections.
    let every: BTreeSet<String> = EVERY_STEP.iter().map(|s| s.to_string()).collect();
    let missing: Vec<&String> = every.difference(&covered).collect();
    assert!(missing.is_empty(), "steps no program runs: {missing:?}");
    for code in ["iteration_limit", "repeats", "cue_failed", "no_cues"] {
        assert!(
            rejected.contains(code),
            "no decision was rejected with {code}: {rejected:?}"
        );
    }
}

#[test]
fn the_generated_modules_check_the_number_of_alternatives() {
    let case = &CASES[0];
    let mut state = State::new();
    let mut problem = Problem {
        tables: vec![Some(vec![0.0; case.alternatives]); case.cues],
    };
    let options = Options {
        seed: 1,
        alternatives: Some(case.alternatives + 1),
    };
    let program = ValidProgram::from_json(case.json).unwrap();
    let binding = program.bind(program.cue_names()).unwrap();
    let mut owned: Vec<TableCue> = (0..case.cues)
        .map(|_| TableCue::new(vec![0.0; case.alternatives]))
        .collect();
    let mut cues: Vec<&mut dyn Cue> = owned.iter_mut().map(|c| c as &mut dyn Cue).collect();
    let expected = Machine::new()
        .run_with(
            &program,
            &binding,
            options,
            &mut cues,
            &mut satisfice_engine::NoObserver,
        )
        .owned();
    let d = (case.run_static)(&mut state, &mut problem, options).owned();
    assert_eq!(d, expected);
    assert_eq!(d.reason.map(|r| r.code()), Some("malformed"));
}

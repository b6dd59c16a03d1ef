//! Runs one named heuristic on every pair of the bench's synthetic environment (83 objects, 9
//! binary cues, 3403 pairs), `ROUNDS` times, for profiling with callgrind:
//! `cargo run --release -p satisfice-tournament --example pairs -- [NAME] [ROUNDS]` (defaults
//! `take_the_best`, 100). It prints the decisions run, their accuracy and the time each took.

use satisfice_compiler::Catalog;
use satisfice_tournament::fit::{Coding, Fit, pairs};
use satisfice_tournament::named;
use satisfice_tournament::score::{PairTable, Scorer};
use satisfice_tournament::synth::{Structure, Synthetic};
use satisfice_tournament::tournament::{gap_of, iteration_bound};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut args = std::env::args().skip(1);
    let name = args.next().unwrap_or_else(|| "take_the_best".to_owned());
    let rounds: u32 = args.next().map(|a| a.parse()).transpose()?.unwrap_or(100);
    let env = Synthetic {
        objects: 83,
        cues: 9,
        structure: Structure::Noisy {
            noise: 0.3,
            binary: true,
        },
        missing: 0.0,
        seed: 7,
    }
    .generate();
    let all: Vec<u32> = (0..env.objects.len() as u32).collect();
    let fit = Fit::new(&env, &all, Coding::None);
    let (list, _) = pairs(&env.criterion, &all);
    let table = PairTable::new(&fit, &list);
    let gap = gap_of(&fit);
    let definition = named::definitions()?
        .into_iter()
        .find(|d| d.name == name)
        .ok_or_else(|| format!("no named heuristic `{name}`"))?;
    let mut heuristic = definition.heuristic.clone();
    heuristic.max_iterations = Some(iteration_bound(fit.cues.len()));
    let catalog = Catalog::shipped()?;
    let program = catalog.assemble(&definition.name, &gap, &heuristic)?;
    let binding = program.bind(gap.cues.iter().map(|cue| cue.id.as_str()))?;
    let mut scorer = Scorer::new();
    let started = std::time::Instant::now();
    let mut accuracy = 0.0;
    for round in 0..rounds {
        accuracy = scorer
            .score(&program, &binding, &table, 0, round)
            .accuracy();
    }
    let decisions = f64::from(rounds) * table.len() as f64;
    let seconds = started.elapsed().as_secs_f64();
    println!(
        "{name}: {decisions:.0} decisions, accuracy {accuracy:.2}%, {:.1} ns each",
        seconds / decisions * 1e9
    );
    Ok(())
}

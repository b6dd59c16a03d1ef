//! Times the paper field on a synthetic environment: `cargo run --release -p
//! satisfice-tournament --example field -- [OBJECTS] [CUES] [JOBS]` (defaults 83, 9, all cores).
//! It prints the decisions run, the seconds and the decisions per second, and the named
//! heuristics' accuracies; the criterion bench `field` measures the same run.

use satisfice_tournament::synth::{Structure, Synthetic};
use satisfice_tournament::{Options, Tournament};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut args = std::env::args().skip(1).map(|a| a.parse::<usize>());
    let objects = args.next().transpose()?.unwrap_or(83);
    let cues = args.next().transpose()?.unwrap_or(9);
    let jobs = args.next().transpose()?;
    let env = Synthetic {
        objects,
        cues,
        structure: Structure::Noisy {
            noise: 0.3,
            binary: true,
        },
        missing: 0.0,
        seed: 7,
    }
    .generate();
    let tournament = Tournament::paper()?;
    let options = Options {
        jobs,
        ..Options::default()
    };
    let started = std::time::Instant::now();
    let outcome = tournament.run(&env, &options, &|_, _| {})?;
    let seconds = started.elapsed().as_secs_f64();
    let decisions = outcome.report.assemblies as f64 * outcome.report.environment.pairs as f64;
    println!(
        "{} assemblies x {} pairs = {decisions:.0} decisions in {seconds:.2} s: {:.2} M/s",
        outcome.report.assemblies,
        outcome.report.environment.pairs,
        decisions / seconds / 1e6
    );
    for n in &outcome.report.named {
        println!("{:<16} {:6.2}%  rank {:?}", n.name, n.accuracy, n.rank);
    }
    Ok(())
}

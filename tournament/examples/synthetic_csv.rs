//! Writes a seeded synthetic environment as CSV on stdout: `cargo run -p
//! satisfice-tournament --example synthetic_csv -- [OBJECTS] [CUES] [SEED] [NOISE]` (defaults
//! 40, 6, 7, 0.3: binary cues, weights drawn at random, normal noise). This made
//! `examples/tournament/synthetic.csv`; a test checks that the file is still what it makes.

use satisfice_tournament::synth::{Structure, Synthetic};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let arg = |i: usize, default: &str| args.get(i).cloned().unwrap_or_else(|| default.to_owned());
    let env = Synthetic {
        objects: arg(0, "40").parse()?,
        cues: arg(1, "6").parse()?,
        structure: Structure::Noisy {
            noise: arg(3, "0.3").parse()?,
            binary: true,
        },
        missing: 0.0,
        seed: arg(2, "7").parse()?,
    }
    .generate();
    print!("{}", env.to_csv());
    Ok(())
}

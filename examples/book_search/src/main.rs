//! The book-search robot as a program of its own: `cargo run --release -p
//! satisfice-book-search -- [--trials N] [--seed N] [--book ROOM|none]`. It runs the paper's
//! experiment, then one mission. `satisfice demo` does the same through the CLI.

use satisfice_book_search::{ROOMS, Robot, World};

fn main() -> std::process::ExitCode {
    match run() {
        Ok(()) => std::process::ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            let mut source = e.source();
            while let Some(s) = source {
                eprintln!("  because: {s}");
                source = s.source();
            }
            std::process::ExitCode::FAILURE
        }
    }
}

fn run() -> Result<(), Box<dyn std::error::Error>> {
    let mut trials = 50usize;
    let mut seed = 0u64;
    let mut book = Some("bedroom".to_owned());
    let mut args = std::env::args().skip(1);
    while let Some(flag) = args.next() {
        let value = args.next().ok_or(format!("{flag} needs a value"))?;
        match flag.as_str() {
            "--trials" => trials = value.parse().map_err(|e| format!("--trials: {e}"))?,
            "--seed" => seed = value.parse().map_err(|e| format!("--seed: {e}"))?,
            "--book" if value == "none" => book = None,
            "--book" if ROOMS.contains(&value.as_str()) => book = Some(value),
            other => return Err(format!("unknown option {other} {value}").into()),
        }
    }
    let mut robot = Robot::new()?;
    println!(
        "Started: Decide-On-Objects compiled, Decide-On-Room assembled at run time in {:.1} µs\n",
        robot.assembly_time.as_secs_f64() * 1e6
    );
    let experiment = robot.experiment(trials, seed, |_| {})?;
    print!("{}", experiment.render());
    let mission = robot.mission(World::paper(book.as_deref()), seed);
    println!();
    print!("{}", mission.render());
    Ok(())
}

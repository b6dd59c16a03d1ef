//! Chooses a loading dock with the robot's own minimax-regret component:
//! `cargo run -p satisfice-host-component`.

use satisfice_engine::{Cue, Machine};
use satisfice_host_component::{DOCKS, catalog, dock_cues};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let catalog = catalog()?;
    let compiled = catalog.compile("choose_dock")?;
    let program = &compiled.program;
    let binding = program.bind(DOCKS.map(|(name, _)| name))?;
    let mut cues = dock_cues();
    let mut cues: Vec<&mut dyn Cue> = cues.iter_mut().map(|c| c as &mut dyn Cue).collect();
    let mut machine = Machine::new();
    let decision = machine.run(program, &binding, &mut cues, 0);
    let chosen: Vec<&str> = decision
        .choice
        .iter()
        .filter_map(|&i| program.alternative(i))
        .collect();
    println!(
        "{} after {} iteration(s): {}",
        if decision.accepted {
            "accepted"
        } else {
            "rejected"
        },
        decision.iterations,
        chosen.join(", ")
    );
    Ok(())
}

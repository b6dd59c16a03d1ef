//! The book-search robot's decisions compiled ahead of time (`build.rs`): each is a module
//! with `decide`, `ALTERNATIVES` and `CUES`, over the robot's cues as one type implementing
//! [`satisfice_engine::aot::Cues`] (static calls, no binding by name).

use satisfice_engine::aot::Cues;
use satisfice_engine::{CueError, Rng};

/// Decide-On-Objects: which objects in the room to inspect.
#[allow(missing_docs)]
pub mod objects {
    include!(concat!(env!("OUT_DIR"), "/objects.rs"));
}

/// Decide-On-Room: which room to search next (take-the-best chooses the cues).
#[allow(missing_docs)]
pub mod room {
    include!(concat!(env!("OUT_DIR"), "/room.rs"));
}

/// What the robot knows of the alternatives of one decision: a value per alternative for
/// each cue in the gap's order (`CUES`), except the distance, which it measures afresh
/// (minus a uniform draw from 0 to 10) each time it is asked.
pub struct World {
    /// Per cue of the gap, a value per alternative; `None` for the distance.
    pub facts: Vec<Option<Vec<f64>>>,
}

impl Cues for World {
    fn evaluate(
        &mut self,
        cue: usize,
        choice: &[u32],
        rng: &mut Rng,
        out: &mut Vec<f64>,
    ) -> Result<(), CueError> {
        match self.facts.get(cue) {
            Some(Some(values)) => {
                for &a in choice {
                    let v = values.get(a as usize).copied();
                    out.push(v.ok_or_else(|| CueError::new(format!("no value for {a}")))?);
                }
                Ok(())
            }
            Some(None) => {
                out.extend(choice.iter().map(|_| -10.0 * rng.next_f64()));
                Ok(())
            }
            None => Err(CueError::new(format!("no cue {cue}"))),
        }
    }
}

/// The objects of the paper's test world, in `objects::CUES` order.
pub fn objects_world() -> World {
    World {
        facts: vec![
            None,
            Some(vec![1.0, 1.0, 0.0, 0.0, 1.0, 1.0]),
            Some(vec![-1.0, -1.0, 1.0, 1.0, 1.0, 1.0]),
            Some(vec![0.8, -0.8, -2.0, 0.6, 0.6, 0.6]),
        ],
    }
}

/// The rooms of the paper's test world, in `room::CUES` order.
pub fn rooms_world() -> World {
    World {
        facts: vec![
            Some(vec![1.0; 4]),
            Some(vec![0.0, 1.0, 1.0, 0.0]),
            Some(vec![0.5; 4]),
            None,
        ],
    }
}

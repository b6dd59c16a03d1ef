//! Specialisation: what validation works out once about a program so that its runs do less.
//!
//! A [`crate::ValidProgram`] carries a [`Plan`]: per sub-program, facts the general steps
//! would recompute every iteration (the gap's cues in validity order for `by_validity`), and
//! the choice of specialised forms of steps (an identity aggregate that leaves the evaluation
//! to be read from the assessment matrix instead of copying it; dense ranks of one or two
//! rows by comparison instead of a sort). Each specialised form computes exactly what the
//! general step computes and reports the same events, so decisions and traces are the same;
//! [`crate::ValidProgram::general`] turns them off, and the differential tests run every
//! program both ways (`engine/tests/specialised.rs`).

use crate::components::cmp_real;
use crate::program::Program;

/// The specialised facts of a program, per sub-program in program order.
#[derive(Clone, Debug, Default, PartialEq)]
pub(crate) struct Plan {
    /// Whether the specialised forms are used (false: the general steps only).
    pub(crate) specialised: bool,
    subs: Vec<SubPlan>,
}

/// One sub-program's facts.
#[derive(Clone, Debug, Default, PartialEq)]
pub(crate) struct SubPlan {
    /// The gap's cues, most valid first, cues without a validity last, ties in gap order: the
    /// order in which `by_validity` fetches them.
    pub(crate) validity_order: Vec<u32>,
}

impl Plan {
    /// The plan of a validated program, specialised.
    pub(crate) fn of(program: &Program) -> Plan {
        let subs = program
            .subprograms
            .iter()
            .map(|sub| {
                let key = |j: &u32| {
                    let v = sub
                        .gap
                        .cues
                        .get(*j as usize)
                        .and_then(|c| c.validity)
                        .unwrap_or(f64::NAN);
                    if v.is_nan() { f64::NEG_INFINITY } else { v }
                };
                let mut validity_order: Vec<u32> = (0..sub.gap.cues.len() as u32).collect();
                // A stable sort: ties keep gap order, as the general step's does.
                validity_order.sort_by(|a, b| cmp_real(key(b), key(a)));
                SubPlan { validity_order }
            })
            .collect();
        Plan {
            specialised: true,
            subs,
        }
    }

    /// The facts of sub-program `index` (empty ones for an index out of range).
    pub(crate) fn sub(&self, index: usize) -> &SubPlan {
        static EMPTY: SubPlan = SubPlan {
            validity_order: Vec::new(),
        };
        self.subs.get(index).unwrap_or(&EMPTY)
    }
}

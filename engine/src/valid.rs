//! Validated programs, and the host's cues bound to them by name.
//!
//! A [`Program`] is plain data: built by hand, compiled, or read from JSON. [`ValidProgram`]
//! is one that passed [`Program::validate`]; it is the only kind a [`crate::Machine`] runs, so
//! no run checks the program again. Cues are bound by name: [`ValidProgram::bind`] takes the
//! names of the host's cues in the host's order, once, and returns a [`Binding`] that every
//! run uses to find the cue for each cue of the gap. Reordering the cues in a manifest
//! therefore changes nothing for the host.

use std::sync::atomic::{AtomicU64, Ordering};

use crate::host::{Component, Components};
use crate::plan::Plan;
use crate::program::{AlternativesSpec, Program, ProgramError, SubProgramId, Take};

/// Gives every validated program an identity, so a binding is used with its own program only.
static NEXT_ID: AtomicU64 = AtomicU64::new(1);

/// A program that passed [`Program::validate`]. It reads like the [`Program`] it wraps
/// (`Deref`) but cannot be changed; [`ValidProgram::into_program`] hands the program back for
/// editing, after which it must be validated again.
#[derive(Clone, Debug)]
pub struct ValidProgram {
    program: Program,
    id: u64,
    /// The implementations of the program's host components, by index.
    components: Vec<Component>,
    /// What validation worked out for the program's runs ([`crate::plan`]).
    plan: Plan,
}

impl PartialEq for ValidProgram {
    fn eq(&self, other: &ValidProgram) -> bool {
        self.program == other.program
    }
}

impl std::ops::Deref for ValidProgram {
    type Target = Program;

    fn deref(&self) -> &Program {
        &self.program
    }
}

impl TryFrom<Program> for ValidProgram {
    type Error = ProgramError;

    fn try_from(program: Program) -> Result<ValidProgram, ProgramError> {
        ValidProgram::new(program)
    }
}

impl ValidProgram {
    /// Validates a program that runs no host components.
    pub fn new(program: Program) -> Result<ValidProgram, ProgramError> {
        ValidProgram::with_components(program, &Components::new())
    }

    /// Validates a program and ties each of its host components to its implementation in
    /// `components`; a host component without one (or with one for another slot) is an error.
    pub fn with_components(
        program: Program,
        components: &Components,
    ) -> Result<ValidProgram, ProgramError> {
        program.validate()?;
        let mut tied = Vec::with_capacity(program.components.len());
        for spec in &program.components {
            let Some(c) = components.get(&spec.id) else {
                return Err(ProgramError::MissingComponent {
                    id: spec.id.clone(),
                    message: "no implementation is registered; register one by its id".into(),
                });
            };
            if c.slot() != spec.slot {
                return Err(ProgramError::MissingComponent {
                    id: spec.id.clone(),
                    message: format!(
                        "the registered implementation fills {:?}, the library declares {:?}",
                        c.slot(),
                        spec.slot
                    ),
                });
            }
            tied.push(c.clone());
        }
        let plan = Plan::of(&program);
        Ok(ValidProgram {
            program,
            id: NEXT_ID.fetch_add(1, Ordering::Relaxed),
            components: tied,
            plan,
        })
    }

    /// The same program, run with the general form of every step only: the reference that
    /// the specialised forms are tested against. Decisions and traces are the same either
    /// way; the general form is slower. (Bindings of the program stay valid.)
    pub fn general(mut self) -> ValidProgram {
        self.plan.specialised = false;
        self
    }

    /// Whether runs use the specialised forms of steps (see [`ValidProgram::general`]).
    pub fn is_specialised(&self) -> bool {
        self.plan.specialised
    }

    /// What validation worked out for the program's runs.
    pub(crate) fn plan(&self) -> &Plan {
        &self.plan
    }

    /// Sub-program `sub`'s cues in the order `by_validity` fetches them: most valid first,
    /// cues without a validity last, ties in gap order (empty for a sub-program out of range).
    pub fn validity_order(&self, sub: SubProgramId) -> &[u32] {
        &self.plan.sub(sub.index()).validity_order
    }

    /// The TAKE that sub-program `sub`'s ORDER may compute straight from a one-column
    /// evaluation, without dense ranks, when nothing reads the ranks.
    pub fn fused_take(&self, sub: SubProgramId) -> Option<Take> {
        self.plan.sub(sub.index()).fused_take
    }

    /// Whether a rejected iteration that came back to where it started rejects the decision
    /// with [`crate::RejectReason::Repeats`]: true unless a sub-program has a host step or
    /// Take-The-Last, whose next iteration may differ though nothing visible changed.
    pub fn detects_repeats(&self) -> bool {
        self.plan.repeatable
    }

    /// Parses a program from JSON (checking its format version first) and validates it.
    pub fn from_json(text: &str) -> Result<ValidProgram, ProgramError> {
        ValidProgram::new(Program::parse_json(text)?)
    }

    /// Parses a program that may run host components from JSON, validates it, and ties its
    /// host components to `components`.
    pub fn from_json_with(
        text: &str,
        components: &Components,
    ) -> Result<ValidProgram, ProgramError> {
        ValidProgram::with_components(Program::parse_json(text)?, components)
    }

    /// The implementation of host component `index`.
    pub(crate) fn component(&self, index: u32) -> Option<&Component> {
        self.components.get(index as usize)
    }

    /// The program.
    pub fn program(&self) -> &Program {
        &self.program
    }

    /// The program back, to edit it.
    pub fn into_program(self) -> Program {
        self.program
    }

    /// The names of the entry gap's cues the host supplies (meta cues, which the engine
    /// computes, left out), in gap order.
    pub fn cue_names(&self) -> impl Iterator<Item = &str> {
        self.program
            .entry()
            .into_iter()
            .flat_map(|s| s.gap.cues.iter())
            .filter(|c| c.meta.is_none())
            .map(|c| c.name.as_str())
    }

    /// The entry gap's alternatives by name, when the gap names them (not when the host gives
    /// their number at run time).
    pub fn alternative_names(&self) -> Option<&[String]> {
        match &self.program.entry()?.gap.alternatives {
            AlternativesSpec::Named(names) => Some(names),
            _ => None,
        }
    }

    /// The name of alternative `index` of the entry gap, such as a member of a decision's
    /// choice.
    pub fn alternative(&self, index: u32) -> Option<&str> {
        self.alternative_names()?
            .get(index as usize)
            .map(String::as_str)
    }

    /// Binds the host's cues by name: `names` are the cues the host will pass to every run,
    /// in the order it will pass them. Every cue of the entry gap the host supplies must be
    /// named once; nothing else may be.
    pub fn bind<N: AsRef<str>>(
        &self,
        names: impl IntoIterator<Item = N>,
    ) -> Result<Binding, BindError> {
        let gap = self.program.entry().map(|s| &s.gap.cues[..]).unwrap_or(&[]);
        let mut host: Vec<Option<u32>> = vec![None; gap.len()];
        let mut count = 0usize;
        for (position, name) in names.into_iter().enumerate() {
            let name = name.as_ref();
            let Some(j) = gap.iter().position(|c| c.name == name) else {
                return Err(BindError::UnknownCue {
                    name: name.to_owned(),
                    known: self.cue_names().map(str::to_owned).collect(),
                });
            };
            if gap.get(j).is_some_and(|c| c.meta.is_some()) {
                return Err(BindError::MetaCue {
                    name: name.to_owned(),
                });
            }
            let Some(slot) = host.get_mut(j) else {
                continue;
            };
            if slot.is_some() {
                return Err(BindError::DuplicateCue {
                    name: name.to_owned(),
                });
            }
            *slot = Some(u32::try_from(position).unwrap_or(u32::MAX));
            count = position + 1;
        }
        if let Some((c, _)) = gap
            .iter()
            .zip(&host)
            .find(|(c, h)| c.meta.is_none() && h.is_none())
        {
            return Err(BindError::MissingCue {
                name: c.name.clone(),
            });
        }
        Ok(Binding {
            program: self.id,
            host,
            count,
        })
    }

    /// Whether a run of this program with `binding`, `cues` host cues and `alternatives` (as
    /// `Options::alternatives` gives them) is well formed: the binding was made for this program, the host passes as many cues as it
    /// names, and the number of alternatives agrees with the entry gap. A run that is not is
    /// rejected by the machine with reason `malformed`; embedders (the C ABI, Python) call this
    /// first, so that the misuse is an error of the call, not a decision.
    pub fn check_run(
        &self,
        binding: &Binding,
        cues: usize,
        alternatives: Option<usize>,
    ) -> Result<(), RunError> {
        if !binding.fits(self) {
            return Err(RunError::ForeignBinding);
        }
        if cues != binding.len() {
            return Err(RunError::CueCount {
                given: cues,
                bound: binding.len(),
            });
        }
        let named = match self.program.entry().map(|s| &s.gap.alternatives) {
            Some(AlternativesSpec::Named(names)) => Some(names.len()),
            Some(AlternativesSpec::Host) => None,
            Some(AlternativesSpec::ParentCues) | None => return Err(RunError::MetaEntry),
        };
        match (named, alternatives) {
            (Some(n), Some(m)) if n != m => Err(RunError::AlternativeCount { named: n, given: m }),
            (None, None | Some(0)) => Err(RunError::AlternativesNeeded),
            _ => Ok(()),
        }
    }

    /// The identity a binding of this program carries.
    pub(crate) fn id(&self) -> u64 {
        self.id
    }
}

/// Where each cue of a program's entry gap is among the host's cues: made once by
/// [`ValidProgram::bind`], used by every run of that program.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Binding {
    program: u64,
    /// Per cue of the gap, in gap order: its position among the host's cues (`None` for a
    /// meta cue).
    host: Vec<Option<u32>>,
    /// How many cues the host passes.
    count: usize,
}

impl Binding {
    /// How many cues the host passes to each run.
    pub fn len(&self) -> usize {
        self.count
    }

    /// Whether the host passes no cues.
    pub fn is_empty(&self) -> bool {
        self.count == 0
    }

    /// Whether this binding was made for `program`.
    pub(crate) fn fits(&self, program: &ValidProgram) -> bool {
        self.program == program.id()
    }

    /// The host's position of gap cue `j`.
    pub(crate) fn host(&self, j: usize) -> Option<usize> {
        self.host.get(j).copied().flatten().map(|p| p as usize)
    }
}

/// Why the host's cues could not be bound to a program.
#[derive(Clone, Debug, PartialEq, Eq)]
#[non_exhaustive]
pub enum BindError {
    /// A name that is no cue of the gap.
    UnknownCue {
        /// The name.
        name: String,
        /// The cues the host must supply.
        known: Vec<String>,
    },
    /// A cue of the gap that no name binds.
    MissingCue {
        /// The cue.
        name: String,
    },
    /// A cue named twice.
    DuplicateCue {
        /// The cue.
        name: String,
    },
    /// A meta cue, which the engine computes itself.
    MetaCue {
        /// The cue.
        name: String,
    },
}

impl std::fmt::Display for BindError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            BindError::UnknownCue { name, known } => {
                let known: Vec<String> = known.iter().map(|k| format!("`{k}`")).collect();
                write!(
                    f,
                    "`{name}` is no cue of the program's gap (its cues: {})",
                    known.join(", ")
                )
            }
            BindError::MissingCue { name } => write!(f, "no cue is bound to `{name}`"),
            BindError::DuplicateCue { name } => write!(f, "cue `{name}` is bound twice"),
            BindError::MetaCue { name } => write!(
                f,
                "`{name}` is a meta cue, computed by the engine; leave it out"
            ),
        }
    }
}

impl std::error::Error for BindError {}

/// Why a run is not well formed ([`ValidProgram::check_run`]): a mistake of the caller's, not
/// an outcome of the decision.
#[derive(Clone, Debug, PartialEq, Eq)]
#[non_exhaustive]
pub enum RunError {
    /// The binding was made for another program.
    ForeignBinding,
    /// The host passes a number of cues other than the binding names.
    CueCount {
        /// The cues passed.
        given: usize,
        /// The cues the binding names.
        bound: usize,
    },
    /// The host gives a number of alternatives other than the gap names.
    AlternativeCount {
        /// The alternatives the gap names.
        named: usize,
        /// The number the host gave.
        given: usize,
    },
    /// The gap takes its alternatives from the host, and the host gave none.
    AlternativesNeeded,
    /// The entry is a meta-decision, which runs only inside its parent.
    MetaEntry,
}

impl RunError {
    /// A stable code for the kind of mistake (`foreign-binding`, `cue-count`,
    /// `alternative-count`, `alternatives-needed`, `meta-entry`).
    pub fn code(&self) -> &'static str {
        match self {
            RunError::ForeignBinding => "foreign-binding",
            RunError::CueCount { .. } => "cue-count",
            RunError::AlternativeCount { .. } => "alternative-count",
            RunError::AlternativesNeeded => "alternatives-needed",
            RunError::MetaEntry => "meta-entry",
        }
    }
}

impl std::fmt::Display for RunError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            RunError::ForeignBinding => {
                f.write_str("the cues were bound to another program; bind them to this one")
            }
            RunError::CueCount { given, bound } => {
                write!(f, "{given} cues were passed, but the binding names {bound}")
            }
            RunError::AlternativeCount { named, given } => write!(
                f,
                "the gap names {named} alternatives, but the run was given {given}"
            ),
            RunError::AlternativesNeeded => f.write_str(
                "the gap takes its alternatives from the host, and the run was given none",
            ),
            RunError::MetaEntry => f.write_str(
                "the program's entry is a meta-decision, which runs only inside its parent",
            ),
        }
    }
}

impl std::error::Error for RunError {}

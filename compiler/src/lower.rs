//! Lowering: selected assemblies to the engine's [`Program`].
//!
//! Each decision becomes a [`SubProgram`] whose seven states run its components in loop
//! order; a `take_the_best` slot becomes a call of the nested decision's sub-program. The
//! entry decision is sub-program 0; nested decisions follow, each compiled once. Components
//! are lowered by id to the engine's built-in implementations; a library component with no
//! built-in implementation cannot be lowered.

use satisfice_engine::program::{
    Accept, Aggregate, AlternativesSpec, Assess, BoolOp, CondorcetPolicy, CueSpec,
    DominatingPolicy, EliminateCount, GapSpec, KeepPolicy, Limit, MetaCueKind, Order, QualityBound,
    QualityRel, SignedPolicy, SizeRel, Step, SubProgram, SubProgramId, Take, TakeCount,
    UpdateAlternatives, UpdateCues,
};
use satisfice_engine::{PROGRAM_FORMAT_VERSION, Program, StateId};

use crate::manifest::{Alternatives, AlternativesFrom, Gap, MetaCue, ParamValue, QualityRelation};
use crate::model::Library;
use crate::select::{Candidate, Selection};

/// The iteration bound of a decision that sets none.
pub const DEFAULT_MAX_ITERATIONS: u32 = 100;

/// Why an assembly cannot be lowered.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum LowerError {
    /// The engine has no implementation of the component (or of this parameter value).
    NoImplementation {
        /// The component.
        component: String,
        /// What is missing.
        detail: String,
    },
    /// A quality requirement on a cue the gap does not have.
    UnknownCue(String),
}

impl std::fmt::Display for LowerError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            LowerError::NoImplementation { component, detail } => {
                write!(
                    f,
                    "the engine has no implementation of `{component}`{detail}"
                )
            }
            LowerError::UnknownCue(c) => write!(f, "quality requirement on unknown cue `{c}`"),
        }
    }
}

impl std::error::Error for LowerError {}

fn param<'a>(lib: &'a Library, c: &'a Candidate, name: &str) -> Option<&'a ParamValue> {
    let comp = lib.components.get(c.choice.component)?;
    let i = comp.def.params.iter().position(|p| p.name == name)?;
    c.choice.values.get(i)
}

fn symbol<'a>(lib: &'a Library, c: &'a Candidate, name: &str) -> Option<&'a str> {
    match param(lib, c, name) {
        Some(ParamValue::Symbol(s)) => Some(s),
        _ => None,
    }
}

fn boolean(lib: &Library, c: &Candidate, name: &str) -> Option<bool> {
    match param(lib, c, name) {
        Some(ParamValue::Bool(b)) => Some(*b),
        _ => None,
    }
}

fn limit(lib: &Library, c: &Candidate, name: &str) -> Option<Limit> {
    match param(lib, c, name) {
        Some(ParamValue::Symbol(s)) if s == "unlimited" => Some(Limit::Unlimited),
        Some(ParamValue::Int(n)) if *n >= 1 => u32::try_from(*n).ok().map(Limit::AtMost),
        _ => None,
    }
}

/// The engine step for a candidate; `nested` maps its nested decision to a sub-program.
pub fn step(
    lib: &Library,
    c: &Candidate,
    nested: impl FnOnce(&str) -> Option<SubProgramId>,
) -> Result<Step, LowerError> {
    let id = lib
        .components
        .get(c.choice.component)
        .map(|m| m.def.id.as_str())
        .unwrap_or("?");
    let missing = |detail: &str| LowerError::NoImplementation {
        component: id.to_owned(),
        detail: detail.to_owned(),
    };
    let bad = || missing(" with these parameter values");
    Ok(match id {
        "keep" => Step::UpdateAlternatives(UpdateAlternatives::Keep {
            policy: match symbol(lib, c, "policy") {
                Some("all") => KeepPolicy::All,
                Some("taken") => KeepPolicy::Taken,
                Some("none") => KeepPolicy::None,
                _ => return Err(bad()),
            },
            capacity: limit(lib, c, "capacity").ok_or_else(bad)?,
        }),
        "fetch" => Step::UpdateCues(UpdateCues::Fetch {
            reuse: boolean(lib, c, "reuse").ok_or_else(bad)?,
            iter_add: limit(lib, c, "iter_add").ok_or_else(bad)?,
        }),
        "take_the_best" => {
            let name = c
                .nested
                .as_deref()
                .ok_or_else(|| missing(": no nested decision"))?;
            Step::UpdateCues(UpdateCues::TakeTheBest {
                decision: nested(name)
                    .ok_or_else(|| missing(": its nested decision did not compile"))?,
            })
        }
        "all_cues" => Step::Assess(Assess::AllCues),
        "identity" => Step::Aggregate(Aggregate::Identity),
        "boolean" => Step::Aggregate(Aggregate::Boolean(match symbol(lib, c, "op") {
            Some("and") => BoolOp::And,
            Some("or") => BoolOp::Or,
            _ => return Err(bad()),
        })),
        "signed" => Step::Aggregate(Aggregate::Signed(match symbol(lib, c, "policy") {
            Some("tallying") => SignedPolicy::Tallying,
            Some("dawes") => SignedPolicy::Dawes,
            _ => return Err(bad()),
        })),
        "sum" => Step::Aggregate(Aggregate::Sum {
            weighted: match symbol(lib, c, "policy") {
                Some("unweighted") => false,
                Some("weighted") => true,
                _ => return Err(bad()),
            },
            normalize: boolean(lib, c, "normalize").ok_or_else(bad)?,
        }),
        "condorcet" => Step::Order(Order::Condorcet(match symbol(lib, c, "policy") {
            Some("copeland") => CondorcetPolicy::Copeland,
            Some("sequential_majority") => CondorcetPolicy::SequentialMajority,
            Some("confirming_dimensions") => CondorcetPolicy::ConfirmingDimensions,
            _ => return Err(bad()),
        })),
        "lexicographic" => Step::Order(Order::Lexicographic),
        "dominating" => Step::Order(Order::Dominating {
            strict: boolean(lib, c, "strict").ok_or_else(bad)?,
            policy: match symbol(lib, c, "policy") {
                Some("majority_rule") => DominatingPolicy::MajorityRule,
                Some("pareto_fronts") => DominatingPolicy::ParetoFronts,
                _ => return Err(bad()),
            },
        }),
        "take_best" => Step::Take(Take::TakeBest {
            n: match symbol(lib, c, "n") {
                Some("one") => TakeCount::One,
                Some("all_tied") => TakeCount::AllTied,
                _ => return Err(bad()),
            },
            random_ties: boolean(lib, c, "random_ties").ok_or_else(bad)?,
        }),
        "eliminate_worst" => Step::Take(Take::EliminateWorst {
            n: match param(lib, c, "n") {
                Some(ParamValue::Symbol(s)) if s == "all_tied" => EliminateCount::AllTied,
                Some(ParamValue::Int(n)) if *n >= 1 => {
                    EliminateCount::Worst(u32::try_from(*n).map_err(|_| bad())?)
                }
                _ => return Err(bad()),
            },
            random_ties: boolean(lib, c, "random_ties").ok_or_else(bad)?,
            force_take: boolean(lib, c, "force_take").ok_or_else(bad)?,
        }),
        "always" => Step::Accept(Accept::Always),
        "satisficing" => Step::Accept(Accept::Satisficing),
        "size" => Step::Accept(Accept::Size {
            rel: match symbol(lib, c, "relation") {
                Some("eq") => SizeRel::Eq,
                Some("neq") => SizeRel::Neq,
                Some("lt") => SizeRel::Lt,
                Some("leq") => SizeRel::Leq,
                Some("gt") => SizeRel::Gt,
                Some("geq") => SizeRel::Geq,
                _ => return Err(bad()),
            },
            n: match param(lib, c, "n") {
                Some(ParamValue::Int(n)) => u32::try_from(*n).map_err(|_| bad())?,
                _ => return Err(bad()),
            },
        }),
        _ => return Err(missing("")),
    })
}

/// The engine's view of a gap.
pub fn gap_spec(gap: &Gap) -> Result<GapSpec, LowerError> {
    let alternatives = match &gap.alternatives {
        Alternatives::List(names) => AlternativesSpec::Named(names.clone()),
        Alternatives::From(source) => match source.from {
            AlternativesFrom::ParentCues => AlternativesSpec::ParentCues,
            AlternativesFrom::Host => AlternativesSpec::Host,
        },
    };
    let cues = gap
        .cues
        .iter()
        .map(|c| CueSpec {
            name: c.id.clone(),
            validity: c.validity,
            weight: c.weight.unwrap_or(1.0),
            meta: c.meta.map(|m| match m {
                MetaCue::Validity => MetaCueKind::Validity,
            }),
        })
        .collect();
    let mut quality = Vec::new();
    for q in &gap.requirements.quality {
        let cue = gap
            .cues
            .iter()
            .position(|c| c.id == q.cue)
            .ok_or_else(|| LowerError::UnknownCue(q.cue.clone()))?;
        quality.push(QualityBound {
            cue: cue as u32,
            rel: match q.rel {
                QualityRelation::Above => QualityRel::Above,
                QualityRelation::AtLeast => QualityRel::AtLeast,
                QualityRelation::Below => QualityRel::Below,
                QualityRelation::AtMost => QualityRel::AtMost,
            },
            value: q.value,
        });
    }
    Ok(GapSpec {
        alternatives,
        cues,
        quality,
    })
}

/// One decision ready to lower: its name, gap, selection and iteration bound.
pub struct Lowerable<'a> {
    /// The decision's id.
    pub name: &'a str,
    /// Its gap.
    pub gap: &'a Gap,
    /// Its selected assembly.
    pub selection: &'a Selection,
    /// Its iteration bound.
    pub max_iterations: Option<u32>,
}

/// Lowers decisions to one program. `decisions[0]` is the entry; `index_of` maps a nested
/// decision's id to its position in `decisions`.
pub fn program(
    lib: &Library,
    decisions: &[Lowerable<'_>],
    index_of: impl Fn(&str) -> Option<usize>,
) -> Result<Program, LowerError> {
    let mut subprograms = Vec::with_capacity(decisions.len());
    for d in decisions {
        let mut steps = Vec::with_capacity(7);
        for c in &d.selection.slots {
            steps.push(step(lib, c, |name| {
                index_of(name).map(|i| SubProgramId(i as u32))
            })?);
        }
        let steps: [Step; 7] = steps.try_into().map_err(|_| LowerError::NoImplementation {
            component: d.name.to_owned(),
            detail: ": an assembly needs seven steps".to_owned(),
        })?;
        subprograms.push(SubProgram {
            name: d.name.to_owned(),
            gap: gap_spec(d.gap)?,
            states: SubProgram::loop_of(steps),
            start: StateId(0),
            max_iterations: d.max_iterations.unwrap_or(DEFAULT_MAX_ITERATIONS),
        });
    }
    let max_depth = nesting_depth(&subprograms);
    Ok(Program {
        format_version: PROGRAM_FORMAT_VERSION,
        entry: SubProgramId(0),
        max_depth,
        subprograms,
    })
}

/// The longest chain of meta-decision calls from the entry (0 when there are none).
fn nesting_depth(subprograms: &[SubProgram]) -> u32 {
    fn depth(subprograms: &[SubProgram], i: usize, budget: usize) -> u32 {
        if budget == 0 {
            return 0;
        }
        subprograms
            .get(i)
            .map(|s| {
                s.states
                    .iter()
                    .filter_map(|st| match st.step {
                        Step::UpdateCues(UpdateCues::TakeTheBest { decision }) => {
                            Some(1 + depth(subprograms, decision.index(), budget - 1))
                        }
                        _ => None,
                    })
                    .max()
                    .unwrap_or(0)
            })
            .unwrap_or(0)
    }
    depth(subprograms, 0, subprograms.len())
}

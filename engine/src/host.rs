//! Host components: components a library declares (`host = true`) and the host program
//! implements in Rust.
//!
//! A host component fills one slot of the loop (any but ASSESS, whose work, evaluating cues,
//! hosts already do through [`crate::Cue`]). It implements that slot's trait
//! ([`UpdateAlternatives`], [`UpdateCues`], [`Aggregate`], [`Order`], [`Take`], [`Accept`]),
//! reading the same state the built-in components read ([`Inputs`]: the gap, the choice set, the
//! working set, the matrices, the ranks, its parameters as the manifest set them) and writing
//! into a buffer the machine reuses. The host registers implementations by component id in a
//! [`Components`] registry; a compiled program's host steps are tied to them when it becomes a
//! [`crate::ValidProgram`] ([`crate::ValidProgram::with_components`]), so a program whose host
//! component has no implementation never runs.
//!
//! Built-in steps are dispatched with a `match`; only a host step costs a dynamic call. The
//! machine checks what requirement reasoning trusted a host component to do (the size of its
//! choice, the finiteness and shape of what it writes, the quality thresholds it claims to
//! enforce) and rejects the decision with [`crate::RejectReason::GuaranteeBroken`], naming
//! the component, when it did not. An error the component returns rejects the decision with
//! [`crate::RejectReason::ComponentFailed`].
//!
//! A panic in a host component propagates to the caller of [`crate::Machine::run`]; the
//! machine resets every buffer at the start of a run, so the same machine runs the next
//! decision correctly after a caught panic.

use std::sync::Arc;

use crate::program::GapSpec;
pub use crate::program::{HostSlot, Value};
use crate::rng::Rng;

/// A host component's parameter values, by name.
#[derive(Clone, Copy, Debug)]
pub struct Params<'a>(pub(crate) &'a [(String, Value)]);

impl<'a> Params<'a> {
    /// The value of a parameter.
    pub fn get(&self, name: &str) -> Option<&'a Value> {
        self.0.iter().find(|(n, _)| n == name).map(|(_, v)| v)
    }

    /// A symbol parameter's value.
    pub fn symbol(&self, name: &str) -> Option<&'a str> {
        match self.get(name) {
            Some(Value::Symbol(s)) => Some(s),
            _ => None,
        }
    }

    /// An integer parameter's value.
    pub fn int(&self, name: &str) -> Option<i64> {
        match self.get(name) {
            Some(Value::Int(n)) => Some(*n),
            _ => None,
        }
    }

    /// A boolean parameter's value.
    pub fn boolean(&self, name: &str) -> Option<bool> {
        match self.get(name) {
            Some(Value::Bool(b)) => Some(*b),
            _ => None,
        }
    }

    /// Every parameter, in the order the library declares them.
    pub fn iter(&self) -> impl Iterator<Item = (&'a str, &'a Value)> {
        self.0.iter().map(|(n, v)| (n.as_str(), v))
    }
}

/// What a host component reads: the decision's state when its step runs. Fields a slot comes
/// before are empty (an UPDATE_ALTERNATIVES component sees the previous iteration's choice
/// set, choice and working set, and no matrix).
#[derive(Clone, Copy, Debug)]
pub struct Inputs<'a> {
    /// The gap: its cues (names, validities, weights) and quality thresholds.
    pub gap: &'a GapSpec,
    /// The component's parameters.
    pub params: Params<'a>,
    /// The iteration, from 1.
    pub iteration: u32,
    /// How many alternatives the gap has.
    pub alternatives: usize,
    /// The choice set C, as alternative indices (for UPDATE_ALTERNATIVES: the previous one).
    pub choice_set: &'a [u32],
    /// The working set W, as gap cue indices (for UPDATE_CUES: the previous one).
    pub working_set: &'a [u32],
    /// For each cue of the gap, whether a working set has held it in this decision.
    pub used: &'a [bool],
    /// The assessment matrix M, column-major: column `j` is cue `working_set[j]` on all of C.
    pub matrix: &'a [f64],
    /// The evaluation E, column-major, with `evaluation_columns` columns.
    pub evaluation: &'a [f64],
    /// The number of columns of E.
    pub evaluation_columns: usize,
    /// The ranks, one per member of C (0 is best).
    pub ranks: &'a [u32],
    /// The choice A' as positions in C (for UPDATE_ALTERNATIVES: the previous choice, as
    /// alternative indices).
    pub choice: &'a [u32],
}

/// Why a host component could not do its work.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ComponentError {
    /// What went wrong, in words.
    pub message: String,
}

impl ComponentError {
    /// An error with a message.
    pub fn new(message: impl Into<String>) -> ComponentError {
        ComponentError {
            message: message.into(),
        }
    }
}

impl std::fmt::Display for ComponentError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.message)
    }
}

impl std::error::Error for ComponentError {}

/// An UPDATE_ALTERNATIVES component: writes the new choice set C (alternative indices, each
/// below `inputs.alternatives`, none twice).
pub trait UpdateAlternatives: Send + Sync {
    /// Writes C into `out` (cleared).
    fn update_alternatives(
        &self,
        inputs: &Inputs<'_>,
        rng: &mut Rng,
        out: &mut Vec<u32>,
    ) -> Result<(), ComponentError>;
}

/// An UPDATE_CUES component: writes the new working set W (gap cue indices, none twice); the
/// machine marks them used.
pub trait UpdateCues: Send + Sync {
    /// Writes W into `out` (cleared).
    fn update_cues(
        &self,
        inputs: &Inputs<'_>,
        rng: &mut Rng,
        out: &mut Vec<u32>,
    ) -> Result<(), ComponentError>;
}

/// An AGGREGATE component: writes the evaluation E from M (column-major, every value finite).
pub trait Aggregate: Send + Sync {
    /// Writes E into `out` (cleared) and returns its number of columns (at least 1).
    fn aggregate(
        &self,
        inputs: &Inputs<'_>,
        rng: &mut Rng,
        out: &mut Vec<f64>,
    ) -> Result<usize, ComponentError>;
}

/// An ORDER component: writes one rank per member of C (0 is best; equal ranks tie).
pub trait Order: Send + Sync {
    /// Writes the ranks into `out` (cleared).
    fn order(
        &self,
        inputs: &Inputs<'_>,
        rng: &mut Rng,
        out: &mut Vec<u32>,
    ) -> Result<(), ComponentError>;
}

/// A TAKE component: writes the choice A' as positions in C, in C order, none twice.
pub trait Take: Send + Sync {
    /// Writes A' into `out` (cleared).
    fn take(
        &self,
        inputs: &Inputs<'_>,
        rng: &mut Rng,
        out: &mut Vec<u32>,
    ) -> Result<(), ComponentError>;
}

/// An ACCEPT component: whether the choice is accepted.
pub trait Accept: Send + Sync {
    /// Accepts or rejects `inputs.choice`.
    fn accept(&self, inputs: &Inputs<'_>) -> Result<bool, ComponentError>;
}

/// A host component's implementation, for the slot it fills.
#[derive(Clone)]
#[non_exhaustive]
pub enum Component {
    /// UPDATE_ALTERNATIVES.
    UpdateAlternatives(Arc<dyn UpdateAlternatives>),
    /// UPDATE_CUES.
    UpdateCues(Arc<dyn UpdateCues>),
    /// AGGREGATE.
    Aggregate(Arc<dyn Aggregate>),
    /// ORDER.
    Order(Arc<dyn Order>),
    /// TAKE.
    Take(Arc<dyn Take>),
    /// ACCEPT.
    Accept(Arc<dyn Accept>),
}

impl std::fmt::Debug for Component {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "Component({:?})", self.slot())
    }
}

impl Component {
    /// An UPDATE_ALTERNATIVES implementation.
    pub fn update_alternatives(c: impl UpdateAlternatives + 'static) -> Component {
        Component::UpdateAlternatives(Arc::new(c))
    }

    /// An UPDATE_CUES implementation.
    pub fn update_cues(c: impl UpdateCues + 'static) -> Component {
        Component::UpdateCues(Arc::new(c))
    }

    /// An AGGREGATE implementation.
    pub fn aggregate(c: impl Aggregate + 'static) -> Component {
        Component::Aggregate(Arc::new(c))
    }

    /// An ORDER implementation.
    pub fn order(c: impl Order + 'static) -> Component {
        Component::Order(Arc::new(c))
    }

    /// A TAKE implementation.
    pub fn take(c: impl Take + 'static) -> Component {
        Component::Take(Arc::new(c))
    }

    /// An ACCEPT implementation.
    pub fn accept(c: impl Accept + 'static) -> Component {
        Component::Accept(Arc::new(c))
    }

    /// The slot it fills.
    pub fn slot(&self) -> HostSlot {
        match self {
            Component::UpdateAlternatives(_) => HostSlot::UpdateAlternatives,
            Component::UpdateCues(_) => HostSlot::UpdateCues,
            Component::Aggregate(_) => HostSlot::Aggregate,
            Component::Order(_) => HostSlot::Order,
            Component::Take(_) => HostSlot::Take,
            Component::Accept(_) => HostSlot::Accept,
        }
    }
}

/// Host component implementations by component id: what the host registers.
#[derive(Clone, Debug, Default)]
pub struct Components {
    by_id: Vec<(String, Component)>,
}

impl Components {
    /// An empty registry.
    pub fn new() -> Components {
        Components::default()
    }

    /// Registers (or replaces) the implementation of component `id`.
    pub fn register(&mut self, id: impl Into<String>, component: Component) -> &mut Components {
        let id = id.into();
        match self.by_id.iter_mut().find(|(i, _)| *i == id) {
            Some((_, c)) => *c = component,
            None => self.by_id.push((id, component)),
        }
        self
    }

    /// The implementation of component `id`.
    pub fn get(&self, id: &str) -> Option<&Component> {
        self.by_id.iter().find(|(i, _)| i == id).map(|(_, c)| c)
    }

    /// The registered ids.
    pub fn ids(&self) -> impl Iterator<Item = &str> {
        self.by_id.iter().map(|(i, _)| i.as_str())
    }
}

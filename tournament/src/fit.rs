//! Fitting cues on training objects, and the pairs a heuristic is scored on.
//!
//! The semantics are `docs/semantics.md` §7.3's: cues are coded (as given, or 1 above the cue's
//! training median and 0 otherwise), a cue's validity is R / (R + W) over the training pairs
//! it discriminates (0.5 when it discriminates none), a cue with validity below 0.5 is
//! reversed (its values negated, its validity 1 - v), and its weight is its validity. The
//! pairs are every unordered pair of objects whose criterion values differ, the earlier
//! object first.

/// How cue values are coded before fitting.
#[derive(
    Clone,
    Copy,
    Debug,
    Default,
    PartialEq,
    Eq,
    serde::Serialize,
    serde::Deserialize,
    schemars::JsonSchema,
)]
#[serde(rename_all = "snake_case")]
pub enum Coding {
    /// The values as given.
    #[default]
    None,
    /// 1 above the cue's median on the training objects, else 0 (the 1999 study's coding).
    Median,
}

/// One pair of objects, by index into the environment's objects: `a` comes before `b`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Pair {
    /// The earlier object.
    pub a: u32,
    /// The later object.
    pub b: u32,
    /// Whether `a` has the larger criterion value.
    pub a_larger: bool,
}

/// The pairs among `objects` (indices, in data order) whose criterion values differ, and how
/// many were left out because they tie.
pub fn pairs(criterion: &[f64], objects: &[u32]) -> (Vec<Pair>, usize) {
    let mut out = Vec::new();
    let mut ties = 0;
    for (i, &a) in objects.iter().enumerate() {
        for &b in &objects[i + 1..] {
            let (ca, cb) = (criterion[a as usize], criterion[b as usize]);
            if ca == cb {
                ties += 1;
            } else {
                out.push(Pair {
                    a,
                    b,
                    a_larger: ca > cb,
                });
            }
        }
    }
    (out, ties)
}

/// A cue fitted on training objects.
#[derive(Clone, Debug, PartialEq)]
pub struct FittedCue {
    /// The cue's name.
    pub name: String,
    /// Its validity after orientation, in [0.5, 1].
    pub validity: f64,
    /// `true` when its values were negated (its raw validity was below 0.5).
    pub reversed: bool,
    /// The median its coding splits at (`Coding::Median` only).
    pub median: Option<f64>,
    /// Its weight in the fitted gap (its validity).
    pub weight: f64,
}

/// Cues fitted on a training set, and every object's coded, oriented values.
#[derive(Clone, Debug, PartialEq)]
pub struct Fit {
    /// The cues, in environment order.
    pub cues: Vec<FittedCue>,
    /// `values[j][i]`: cue `j`'s coded, oriented value for object `i` (`None` when missing).
    pub values: Vec<Vec<Option<f64>>>,
}

impl Fit {
    /// Fits every cue of `env` on the `training` objects with `coding`.
    pub fn new(env: &crate::Environment, training: &[u32], coding: Coding) -> Fit {
        let (train_pairs, _) = pairs(&env.criterion, training);
        let mut cues = Vec::with_capacity(env.cues.len());
        let mut values = Vec::with_capacity(env.cues.len());
        for column in &env.cues {
            let median = match coding {
                Coding::None => None,
                Coding::Median => Some(median(
                    training
                        .iter()
                        .filter_map(|&i| column.values[i as usize])
                        .collect(),
                )),
            };
            let coded: Vec<Option<f64>> = column
                .values
                .iter()
                .map(|v| match median {
                    None => *v,
                    Some(m) => v.map(|x| if x > m { 1.0 } else { 0.0 }),
                })
                .collect();
            let (mut right, mut wrong) = (0u64, 0u64);
            for p in &train_pairs {
                let (Some(x), Some(y)) = (coded[p.a as usize], coded[p.b as usize]) else {
                    continue;
                };
                if x == y {
                    continue;
                }
                if (x > y) == p.a_larger {
                    right += 1;
                } else {
                    wrong += 1;
                }
            }
            let raw = if right + wrong == 0 {
                0.5
            } else {
                right as f64 / (right + wrong) as f64
            };
            let reversed = raw < 0.5;
            let validity = if reversed { 1.0 - raw } else { raw };
            values.push(if reversed {
                coded.iter().map(|v| v.map(|x| -x)).collect()
            } else {
                coded
            });
            cues.push(FittedCue {
                name: column.name.clone(),
                validity,
                reversed,
                median,
                weight: validity,
            });
        }
        Fit { cues, values }
    }

    /// The values of cue `j` for a pair as the engine's cues give them: the two oriented
    /// values when both are known, else 0 for both (a cue missing for either object does not
    /// discriminate the pair and adds to neither object's score).
    pub fn pair_values(&self, j: usize, p: &Pair) -> (f64, f64) {
        match (self.values[j][p.a as usize], self.values[j][p.b as usize]) {
            (Some(x), Some(y)) => (x, y),
            _ => (0.0, 0.0),
        }
    }
}

/// The median of some values (the mean of the middle two for an even count; 0 for none).
fn median(mut v: Vec<f64>) -> f64 {
    if v.is_empty() {
        return 0.0;
    }
    v.sort_by(f64::total_cmp);
    let n = v.len();
    if n % 2 == 1 {
        v[n / 2]
    } else {
        (v[n / 2 - 1] + v[n / 2]) / 2.0
    }
}

//! The named heuristics of the 1999 study: four assemblies the engine runs, and regression.
//!
//! Take-the-best, Minimalist, Dawes' rule and Franklin's rule are heuristics written as the
//! `[heuristic]` table of a decision, in `tournament/named/*.toml`, assembled by the compiler
//! from the shipped libraries for each fitted gap and run by the engine like any field
//! assembly. Multiple regression is the one baseline that is not an assembly: ordinary least
//! squares of the criterion on the coded, oriented cues with an intercept, fitted on the
//! training objects (missing values imputed by the training mean), solved by SVD so that
//! collinear cues do not break it.

use nalgebra::{DMatrix, DVector};
use satisfice_compiler::manifest::Heuristic;

use crate::fit::{Fit, Pair};
use crate::score::Score;

/// A named heuristic's definition.
#[derive(Clone, Debug, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Named {
    /// Its name in reports (`take_the_best`, ...).
    pub name: String,
    /// One line on what it does.
    pub summary: String,
    /// Whether it draws random numbers, so that its accuracy is a mean over repeats.
    #[serde(default)]
    pub stochastic: bool,
    /// Its assembly, as a decision's `[heuristic]` table.
    pub heuristic: Heuristic,
}

/// The named heuristics' definitions, as shipped.
pub const DEFINITIONS: [(&str, &str); 4] = [
    (
        "tournament/named/take_the_best.toml",
        include_str!("../named/take_the_best.toml"),
    ),
    (
        "tournament/named/minimalist.toml",
        include_str!("../named/minimalist.toml"),
    ),
    (
        "tournament/named/dawes.toml",
        include_str!("../named/dawes.toml"),
    ),
    (
        "tournament/named/franklin.toml",
        include_str!("../named/franklin.toml"),
    ),
];

/// The name regression goes by in reports.
pub const REGRESSION: &str = "regression";

/// Parses the shipped definitions.
pub fn definitions() -> Result<Vec<Named>, String> {
    DEFINITIONS
        .iter()
        .map(|(file, text)| toml::from_str::<Named>(text).map_err(|e| format!("{file}: {e}")))
        .collect()
}

/// Multiple regression, fitted on `training` and scored on `pairs`: the larger prediction
/// wins, equal predictions are a guess. It reads every cue of both objects (its frugality is
/// the number of cues by definition, not a measurement). A fit that cannot be solved, or whose
/// coefficients or predictions are not finite (values so large or small that least squares
/// overflows), is an error: scoring it would count every pair as a guess.
pub fn regression(
    criterion: &[f64],
    fit: &Fit,
    training: &[u32],
    pairs: &[Pair],
) -> Result<Score, String> {
    let k = fit.cues.len();
    // Training means of the coded, oriented values, for imputation.
    let means: Vec<f64> = fit
        .values
        .iter()
        .map(|column| {
            let known: Vec<f64> = training
                .iter()
                .filter_map(|&i| column.get(i as usize).copied().flatten())
                .collect();
            if known.is_empty() {
                0.0
            } else {
                known.iter().sum::<f64>() / known.len() as f64
            }
        })
        .collect();
    let x = |i: u32, j: usize| -> f64 {
        fit.values
            .get(j)
            .and_then(|c| c.get(i as usize).copied().flatten())
            .unwrap_or(means[j])
    };
    let design = DMatrix::from_fn(training.len(), k + 1, |r, c| {
        if c == 0 { 1.0 } else { x(training[r], c - 1) }
    });
    let y = DVector::from_iterator(
        training.len(),
        training
            .iter()
            .map(|&i| criterion.get(i as usize).copied().unwrap_or(0.0)),
    );
    let beta = design
        .svd(true, true)
        .solve(&y, 1e-10)
        .map_err(|e| format!("least squares could not be solved: {e}"))?;
    if let Some(b) = beta.iter().find(|b| !b.is_finite()) {
        return Err(format!(
            "least squares gave the coefficient {b}: the values are too large or too small for it"
        ));
    }
    let predict = |i: u32| -> f64 { beta[0] + (0..k).map(|j| beta[j + 1] * x(i, j)).sum::<f64>() };
    let mut score = Score::default();
    for p in pairs {
        let (a, b) = (predict(p.a), predict(p.b));
        if !a.is_finite() || !b.is_finite() {
            return Err(format!(
                "a prediction came out as {}: the values are too large for least squares",
                if a.is_finite() { b } else { a }
            ));
        }
        let predicted = if a == b { None } else { Some(a > b) };
        score.add(predicted, p.a_larger);
        score.cues += k as u64;
        score.values += 2 * k as u64;
    }
    Ok(score)
}

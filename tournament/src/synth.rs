//! Seeded synthetic environments with a chosen structure, for tests and benchmarks that must
//! run on a fresh clone (the 1999 study's environments are not part of the project).

use satisfice_engine::Rng;

use crate::env::{CueColumn, Environment};

/// How the criterion depends on the cues.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Structure {
    /// Binary cues; criterion = Σ_j 2^-j c_j: each weight is larger than the sum of all smaller
    /// ones, so take-the-best and the linear rule with these weights choose alike.
    NonCompensatory,
    /// Binary cues; criterion = Σ_j c_j: every cue counts the same.
    Compensatory,
    /// Cues (binary or uniform in [0, 1)) with weights drawn uniformly from [0, 1);
    /// criterion = Σ_j w_j c_j + `noise` × a standard normal draw.
    Noisy {
        /// The noise's standard deviation.
        noise: f64,
        /// Whether cues are binary (else uniform in [0, 1)).
        binary: bool,
    },
}

/// The recipe of a synthetic environment.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Synthetic {
    /// How many objects.
    pub objects: usize,
    /// How many cues.
    pub cues: usize,
    /// How the criterion depends on them.
    pub structure: Structure,
    /// The share of cue values left missing, in [0, 1).
    pub missing: f64,
    /// The seed.
    pub seed: u64,
}

impl Synthetic {
    /// The environment: objects `o1`, `o2`, ..., cues `c1`, `c2`, ..., criterion as the
    /// structure says (computed from the values before any is made missing).
    pub fn generate(&self) -> Environment {
        let mut rng = Rng::new(self.seed);
        let (n, k) = (self.objects, self.cues);
        let binary = !matches!(self.structure, Structure::Noisy { binary: false, .. });
        let weights: Vec<f64> = (0..k)
            .map(|j| match self.structure {
                Structure::NonCompensatory => 0.5f64.powi(j as i32),
                Structure::Compensatory => 1.0,
                Structure::Noisy { .. } => rng.next_f64(),
            })
            .collect();
        let mut values: Vec<Vec<f64>> = vec![Vec::with_capacity(n); k];
        let mut criterion = Vec::with_capacity(n);
        for _ in 0..n {
            let mut c = 0.0;
            for (j, column) in values.iter_mut().enumerate() {
                let v = if binary {
                    f64::from(u8::from(rng.below(2) == 1))
                } else {
                    rng.next_f64()
                };
                c += weights[j] * v;
                column.push(v);
            }
            if let Structure::Noisy { noise, .. } = self.structure {
                c += noise * normal(&mut rng);
            }
            criterion.push(c);
        }
        let cues = values
            .into_iter()
            .enumerate()
            .map(|(j, column)| CueColumn {
                name: format!("c{}", j + 1),
                values: column
                    .into_iter()
                    .map(|v| (rng.next_f64() >= self.missing).then_some(v))
                    .collect(),
            })
            .collect();
        Environment {
            name: "synthetic".into(),
            objects: (1..=n).map(|i| format!("o{i}")).collect(),
            criterion,
            cues,
        }
    }
}

/// A standard normal draw (Box-Muller).
fn normal(rng: &mut Rng) -> f64 {
    let u = 1.0 - rng.next_f64();
    let v = rng.next_f64();
    (-2.0 * u.ln()).sqrt() * (2.0 * std::f64::consts::PI * v).cos()
}

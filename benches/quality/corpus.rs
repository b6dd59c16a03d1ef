//! The generated corpus of decisions the selection-quality harness (`main.rs`) and
//! `tests/selection.rs` score: open slots, size caps, thresholds and cue values with ties,
//! skewed cues and cues that hardly discriminate. Seeded: decision `i` is the same on every
//! machine.

#![allow(clippy::unwrap_used, reason = "a generator of fixed, valid decisions")]

use satisfice::compiler::manifest::{
    Alternatives, CueDecl, Gap, Heuristic, QualityRelation, QualityRequirement, Requirements,
    SizeRelation, SizeRequirement, SlotChoice,
};
use satisfice::engine::Rng;

/// The corpus's seed.
pub const SEED: u64 = 0x5E1E_C710_2024;

/// One generated decision: its gap, heuristic and cue values (per cue, per alternative).
pub struct Case {
    /// The gap.
    pub gap: Gap,
    /// The heuristic.
    pub heuristic: Heuristic,
    /// The cue values, per cue, per alternative.
    pub values: Vec<Vec<f64>>,
}

impl Case {
    /// Its cue values as a sample for selection with data.
    pub fn sample(&self) -> satisfice::compiler::measure::Sample {
        let names: Vec<String> = self.gap.cues.iter().map(|c| c.id.clone()).collect();
        let pairs: Vec<(&str, &[f64])> = names
            .iter()
            .zip(&self.values)
            .map(|(n, v)| (n.as_str(), v.as_slice()))
            .collect();
        satisfice::compiler::measure::Sample::new(&self.gap, &pairs).unwrap()
    }
}

/// A decision drawn from `rng`; `later` draws the decisions after the first 200, with
/// sizes of two and more and a threshold.
pub fn case(rng: &mut Rng, later: bool) -> Case {
    let n = 4 + rng.below(9) as usize;
    let k = 2 + rng.below(4) as usize;
    let mut values = Vec::new();
    for j in 0..k {
        let column: Vec<f64> = match rng.below(4) {
            // Few levels: many ties.
            0 => (0..n).map(|_| rng.below(3) as f64).collect(),
            // Skewed: most small, a few large.
            1 => (0..n)
                .map(|_| (rng.next_f64() * 3.0).exp().floor())
                .collect(),
            // Hardly usable: constant but for one alternative.
            2 if j > 0 => {
                let odd = rng.below(n as u64) as usize;
                (0..n).map(|i| f64::from(u8::from(i == odd))).collect()
            }
            _ => (0..n).map(|_| (rng.next_f64() * 10.0).round()).collect(),
        };
        values.push(column);
    }
    let size = if later {
        match rng.below(3) {
            0 => Some((SizeRelation::Eq, 2)),
            1 => Some((SizeRelation::Geq, 2)),
            _ => Some((SizeRelation::Leq, 3)),
        }
    } else {
        match rng.below(5) {
            0 => None,
            1 => Some((SizeRelation::Eq, 1)),
            2 => Some((SizeRelation::Leq, 2 + rng.below(3) as u32)),
            3 => Some((SizeRelation::Leq, 1)),
            _ => Some((SizeRelation::Geq, 1)),
        }
    };
    // A threshold at the median of the first cue (at its lower third for the later
    // decisions, so that two or more alternatives meet it).
    let quality = (later || rng.below(4) == 0).then(|| QualityRequirement {
        cue: "/c1".into(),
        rel: QualityRelation::AtLeast,
        value: {
            let mut sorted = values[0].clone();
            sorted.sort_by(f64::total_cmp);
            sorted[if later { n / 3 } else { n / 2 }]
        },
    });
    let gap = Gap {
        alternatives: Alternatives::List((0..n).map(|i| format!("a{i}")).collect()),
        cues: (0..k)
            .map(|j| CueDecl {
                id: format!("/c{}", j + 1),
                about: None,
                validity: Some(0.55 + 0.4 * rng.next_f64()),
                weight: Some(0.1 + rng.next_f64()),
                meta: None,
            })
            .collect(),
        requirements: Requirements {
            size: size.map(|(rel, n)| SizeRequirement { rel, n }),
            quality: quality.into_iter().collect(),
        },
    };
    let mut heuristic: Heuristic = toml::from_str(
        "update_alternatives = \"?\"\nupdate_cues = \"?\"\nassess = \"all_cues\"\naggregate = \"?\"\norder = \"?\"\ntake = \"?\"\naccept = \"?\"\n",
    )
    .unwrap();
    let mut gap = gap;
    if rng.below(4) == 0 {
        // Elimination by aspects reads aspects, which an alternative has or lacks: each cue
        // becomes 1 above its median and 0 else, and a threshold asks for the aspect.
        heuristic.take = SlotChoice::Name("eliminate_by_aspects".into());
        for column in &mut values {
            let mut sorted = column.clone();
            sorted.sort_by(f64::total_cmp);
            let median = sorted[sorted.len() / 2];
            for v in column.iter_mut() {
                *v = f64::from(u8::from(*v > median));
            }
        }
        for q in &mut gap.requirements.quality {
            q.value = 1.0;
        }
    }
    if rng.below(5) == 0 {
        heuristic.update_cues = SlotChoice::Name("by_validity".into());
    }
    Case {
        gap,
        heuristic,
        values,
    }
}

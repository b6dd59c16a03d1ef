// The random gaps the differential tests draw, shared by `tests/specialised.rs` (a module)
// and `tests/aot/build.rs` (included): one to six alternatives (two half the time, as in the
// tournament), one to five cues with validities and weights, now and then a quality
// requirement.

/// Validities a cue may declare (none among them).
pub const VALIDITIES: [Option<f64>; 7] = [
    None,
    Some(0.3),
    Some(0.5),
    Some(0.6),
    Some(0.6),
    Some(0.8),
    Some(1.0),
];

/// Weights a cue may have.
pub const WEIGHTS: [f64; 5] = [1.0, 0.5, 2.0, -1.0, 0.0];

/// One of `items`, drawn from `rng`.
pub fn pick<T: Copy>(rng: &mut satisfice_engine::Rng, items: &[T]) -> T {
    items[rng.below(items.len() as u64) as usize]
}

/// A random gap with named alternatives `a0, a1, ...` and cues `/c0, /c1, ...`.
pub fn random_gap(rng: &mut satisfice_engine::Rng) -> satisfice_compiler::manifest::Gap {
    use satisfice_compiler::manifest::{
        Alternatives, CueDecl, Gap, QualityRelation, QualityRequirement, Requirements,
    };
    let alternatives = if rng.below(2) == 0 {
        2
    } else {
        1 + rng.below(6) as usize
    };
    let cues = 1 + rng.below(5) as usize;
    let decls: Vec<CueDecl> = (0..cues)
        .map(|j| CueDecl {
            id: format!("/c{j}"),
            about: None,
            validity: pick(rng, &VALIDITIES),
            weight: Some(pick(rng, &WEIGHTS)),
            meta: None,
        })
        .collect();
    let quality = if rng.below(5) == 0 {
        vec![QualityRequirement {
            cue: format!("/c{}", rng.below(cues as u64)),
            rel: pick(
                rng,
                &[
                    QualityRelation::Above,
                    QualityRelation::AtLeast,
                    QualityRelation::Below,
                    QualityRelation::AtMost,
                ],
            ),
            value: pick(rng, &[0.0, 0.5, 1.0]),
        }]
    } else {
        Vec::new()
    };
    Gap {
        alternatives: Alternatives::List((0..alternatives).map(|i| format!("a{i}")).collect()),
        cues: decls,
        requirements: Requirements {
            size: None,
            quality,
        },
    }
}

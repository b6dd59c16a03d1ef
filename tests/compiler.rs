//! The compiler over the shipped manifests: the figures of the paper's library, cross-checked
//! by an independent brute-force count; selection of Decide-On-Room; lowering, artifacts and
//! the run-time `Catalog` API.

#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::panic,
    reason = "tests fail by panicking"
)]

use std::path::PathBuf;

use satisfice::compiler::Catalog;
use satisfice::compiler::check::{Checked, check_paths};
use satisfice::compiler::manifest::{
    Component, DecisionManifest, DomainItem, Gap, ParamValue, QualityRelation, Ref, Relation,
    SizeRelation,
};
use satisfice::compiler::model::Library;
use satisfice::engine::{Cue, Machine, Options, TableCue, Trace, UniformCue, ValidProgram};
use satisfice_cli::report;

fn shipped() -> Checked {
    let checked = check_paths(&[PathBuf::from("heuristics")]);
    assert!(checked.diagnostics.is_empty(), "{:?}", checked.diagnostics);
    checked
}

fn decision<'a>(checked: &'a Checked, id: &str) -> &'a DecisionManifest {
    &checked.workspace.decision(id).unwrap().item
}

// ---- an independent brute-force count ---------------------------------------------------------

/// The values a parameter takes in the count: the gap's `n` when bound to it, else its
/// enumerated set, else every value of its (finite) domain.
fn values(p: &satisfice::compiler::manifest::Param, size_n: Option<u32>) -> Vec<ParamValue> {
    if p.bind.is_some() {
        return vec![
            size_n.map_or_else(|| p.default.clone().unwrap(), |n| ParamValue::Int(n.into())),
        ];
    }
    if let Some(e) = &p.enumerate {
        return e.clone();
    }
    p.domain
        .iter()
        .flat_map(|d| match d {
            DomainItem::Bool(b) => vec![ParamValue::Bool(*b)],
            DomainItem::Symbol(s) => vec![ParamValue::Symbol(s.clone())],
            DomainItem::Range(r) => (r.min.unwrap()..=r.max.unwrap())
                .map(ParamValue::Int)
                .collect(),
        })
        .collect()
}

/// Every variant (component, values) of one slot.
fn variants(components: &[&Component], size_n: Option<u32>) -> Vec<(Component, Vec<ParamValue>)> {
    let mut out = Vec::new();
    for c in components {
        let mut combos: Vec<Vec<ParamValue>> = vec![vec![]];
        for p in &c.params {
            combos = combos
                .into_iter()
                .flat_map(|prefix| {
                    values(p, size_n).into_iter().map(move |v| {
                        let mut next = prefix.clone();
                        next.push(v);
                        next
                    })
                })
                .collect();
        }
        out.extend(combos.into_iter().map(|v| ((*c).clone(), v)));
    }
    out
}

fn holds(rel: Relation, k: i64, n: i64) -> bool {
    match rel {
        Relation::Eq => k == n,
        Relation::Neq => k != n,
        Relation::Lt => k < n,
        Relation::Leq => k <= n,
        Relation::Gt => k > n,
        Relation::Geq => k >= n,
    }
}

/// Whether a variant lets a choice of size `k` through, and whether it enforces quality.
fn allows(c: &Component, vals: &[ParamValue], k: i64) -> (bool, bool) {
    let value = |name: &str| {
        c.params
            .iter()
            .position(|p| p.name == name)
            .map(|i| &vals[i])
    };
    let mut ok = true;
    let mut quality = false;
    for g in &c.guarantees {
        if !g.when.iter().all(|(name, v)| value(name) == Some(v)) {
            continue;
        }
        quality |= g.enforces_quality;
        if let Some(size) = &g.size {
            let rel = match &size.rel {
                Ref::Literal(r) => *r,
                Ref::Param { param } => match value(param) {
                    Some(ParamValue::Symbol(s)) => Relation::from_name(s).unwrap(),
                    other => panic!("{other:?}"),
                },
            };
            let n = match &size.n {
                Ref::Literal(n) => i64::from(*n),
                Ref::Param { param } => match value(param) {
                    Some(ParamValue::Int(n)) => *n,
                    other => panic!("{other:?}"),
                },
            };
            ok &= holds(rel, k, n);
        }
    }
    (ok, quality)
}

/// Counts assemblies and admissible ones by trying every combination and every size up to
/// 40 (every bound in these manifests is far below that), over the components of `library`
/// (all loaded ones when `None`).
fn brute_force(checked: &Checked, gap: Option<&Gap>, library: Option<&str>) -> (u64, u64) {
    let size_n = gap.and_then(|g| g.requirements.size.map(|s| s.n));
    let ws = &checked.workspace;
    let slots = satisfice::compiler::manifest::Slot::ALL.map(|slot| {
        let comps: Vec<&Component> = ws
            .components
            .iter()
            .filter(|c| {
                library.is_none_or(|name| {
                    ws.library_of(c)
                        .is_some_and(|k| ws.libraries[k].name == name)
                })
            })
            .map(|c| &c.item)
            .filter(|c| c.slot == slot)
            .collect();
        // Each variant's sizes (bit k: size k) and quality flag, computed once.
        variants(&comps, size_n)
            .into_iter()
            .map(|(c, v)| {
                let mask = (0..=40i64).fold(0u64, |m, k| m | (u64::from(allows(&c, &v, k).0) << k));
                (mask, allows(&c, &v, 0).1)
            })
            .collect::<Vec<(u64, bool)>>()
    });
    if slots.iter().any(Vec::is_empty) {
        return (0, 0);
    }
    let required = |k: i64| match gap.and_then(|g| g.requirements.size) {
        None => true,
        Some(req) => {
            let n = i64::from(req.n);
            match req.rel {
                SizeRelation::Eq => k == n,
                SizeRelation::Leq => k <= n,
                SizeRelation::Geq => k >= n,
            }
        }
    };
    let needs_quality = gap.is_some_and(|g| !g.requirements.quality.is_empty());
    let (mut total, mut admissible) = (0u64, 0u64);
    let mut index = [0usize; 7];
    let required_mask = (0..=40i64).fold(0u64, |m, k| m | (u64::from(required(k)) << k));
    'all: loop {
        total += 1;
        let chosen: Vec<&(u64, bool)> = (0..7).map(|s| &slots[s][index[s]]).collect();
        let sizes = chosen.iter().fold(u64::MAX >> 23, |m, (mask, _)| m & mask);
        let quality = chosen.iter().any(|(_, q)| *q);
        if sizes != 0 && sizes & !required_mask == 0 && (!needs_quality || quality) {
            admissible += 1;
        }
        for s in (0..7).rev() {
            index[s] += 1;
            if index[s] < slots[s].len() {
                continue 'all;
            }
            index[s] = 0;
        }
        break;
    }
    (total, admissible)
}

#[test]
fn enumerate_computes_the_papers_figures_and_brute_force_agrees() {
    let checked = shipped();
    let lib = Library::new(&checked.workspace);
    let decisions: Vec<&DecisionManifest> = checked
        .workspace
        .decisions
        .iter()
        .map(|d| &d.item)
        .collect();
    let r = report::enumerate(&lib, &decisions, None, 0).unwrap();

    // All loaded libraries together, and each alone.
    let (total, _) = brute_force(&checked, None, None);
    assert_eq!(r.library.assemblies, total);
    let names: Vec<&str> = r
        .libraries
        .iter()
        .map(|l| l.name.as_deref().unwrap())
        .collect();
    assert_eq!(names, ["paper", "literature"]);
    for l in &r.libraries {
        let (alone, _) = brute_force(&checked, None, l.name.as_deref());
        assert_eq!(l.assemblies, alone, "{names:?}");
    }
    // The literature library fills no assess, order or accept slot: it only extends.
    assert_eq!(r.libraries[1].assemblies, 0);
    assert!(r.library.assemblies > r.libraries[0].assemblies);
    let declared: usize = checked
        .workspace
        .components
        .iter()
        .map(|c| c.item.params.len())
        .sum();
    assert_eq!(r.library.declared_params, declared);
    let most_per_slot: usize = satisfice::compiler::manifest::Slot::ALL
        .iter()
        .map(|slot| {
            checked
                .workspace
                .components
                .iter()
                .filter(|c| c.item.slot == *slot)
                .map(|c| c.item.params.len())
                .max()
                .unwrap_or(0)
        })
        .sum();
    assert_eq!(r.library.max_active_params, most_per_slot);
    for d in &r.decisions {
        let gap = &decision(&checked, &d.id).gap;
        let (_, admissible) = brute_force(&checked, Some(gap), None);
        assert_eq!(d.admissible, admissible, "{}", d.id);
        for (l, c) in names.iter().zip(&d.admissible_by_library) {
            assert_eq!(c.library, *l);
            let (_, alone) = brute_force(&checked, Some(gap), Some(l));
            assert_eq!(c.count, alone, "{} with {l} only", d.id);
        }
    }

    // The paper's figures (section 4.4) and the admissible counts of `docs/semantics.md` §6, for the paper
    // library alone: the second library leaves them as they were.
    let paper = &r.libraries[0];
    assert_eq!(
        (
            paper.assemblies,
            paper.declared_params,
            paper.max_active_params
        ),
        (15552, 18, 13)
    );
    let counts: Vec<(&str, u64)> = r
        .decisions
        .iter()
        .map(|d| (d.id.as_str(), d.admissible_by_library[0].count))
        .collect();
    assert_eq!(
        counts,
        [
            ("decide_on_objects", 12312),
            ("decide_on_room", 5832),
            ("take_the_best", 648)
        ]
    );
}

#[test]
fn decide_on_room_is_assembled_as_in_the_papers_table_1() {
    let checked = shipped();
    let catalog = Catalog::new(&checked.workspace);
    let compiled = catalog.compile("decide_on_room").unwrap();
    let lib = catalog.library();
    let (name, selection) = &compiled.selections[0];
    assert_eq!(name, "decide_on_room");
    let names: Vec<String> = selection
        .slots
        .iter()
        .map(|c| lib.describe(&c.choice))
        .collect();
    // K_A', TTB, A_||, I, Dom, EW_inf, Siz (= 1).
    assert_eq!(
        names,
        ["K_A'", "TTB", "A_par", "I", "Dom", "EW_inf", "Siz(n=1)"]
    );
    assert_eq!(selection.slots[1].nested.as_deref(), Some("take_the_best"));
    assert!(selection.unmatched.is_empty());
    assert_eq!(compiled.selections[1].0, "take_the_best");
    assert_eq!(compiled.program.subprograms.len(), 2);
    assert_eq!(compiled.program.max_depth, 1);
}

/// An error with its sources, as the library reports them: the context first, the cause in
/// `source()`.
fn chain(e: &dyn std::error::Error) -> String {
    let mut text = e.to_string();
    let mut source = e.source();
    while let Some(s) = source {
        text.push_str(&format!(": {s}"));
        source = s.source();
    }
    text
}

fn room_cues() -> (TableCue, TableCue, TableCue, UniformCue) {
    (
        TableCue::new(vec![1.0; 4]),
        TableCue::new(vec![0.0, 1.0, 1.0, 0.0]),
        TableCue::new(vec![0.5; 4]),
        UniformCue::new(-10.0, 0.0),
    )
}

fn run_room(program: &ValidProgram, seed: u64) -> (satisfice::engine::OwnedDecision, String) {
    let (mut a, mut b, mut c, mut d) = room_cues();
    let binding = program
        .bind(["/visited", "/habits", "/doorway_status", "/distance"])
        .unwrap();
    let mut cues: [&mut dyn Cue; 4] = [&mut a, &mut b, &mut c, &mut d];
    let mut trace = Trace::new();
    let outcome = Machine::new()
        .run_with(
            program,
            &binding,
            Options::seed(seed),
            &mut cues,
            &mut trace,
        )
        .owned();
    (outcome, trace.to_json().unwrap())
}

#[test]
fn compiled_decisions_reproduce_the_scenario() {
    let checked = shipped();
    let catalog = Catalog::new(&checked.workspace);
    let room = catalog.compile("decide_on_room").unwrap().program;
    let mut iterations = Vec::new();
    for seed in 0..200 {
        let (d, _) = run_room(&room, seed);
        assert!(d.accepted);
        assert!(d.choice == [1] || d.choice == [2]);
        assert_eq!(d.nested_runs, d.iterations);
        iterations.push(d.iterations);
    }
    assert!(iterations.iter().all(|&i| i == 3 || i == 4));
    assert!(iterations.contains(&3) && iterations.contains(&4));

    let objects = catalog.compile("decide_on_objects").unwrap().program;
    let mut distance = UniformCue::new(-10.0, 0.0);
    let mut visited = TableCue::new(vec![1.0, 1.0, 0.0, 0.0, 1.0, 1.0]);
    let mut doorway = TableCue::new(vec![-1.0, -1.0, 1.0, 1.0, 1.0, 1.0]);
    let mut book = TableCue::new(vec![0.8, -0.8, -2.0, 0.6, 0.6, 0.6]);
    let binding = objects
        .bind(["/distance", "/visited", "/in_doorway", "/is_book"])
        .unwrap();
    let mut cues: [&mut dyn Cue; 4] = [&mut distance, &mut visited, &mut doorway, &mut book];
    let mut machine = Machine::new();
    let d = machine.run(&objects, &binding, &mut cues, 9);
    assert!(d.accepted);
    assert_eq!(d.choice, &[4, 5]);
}

#[test]
fn a_compiled_artifact_runs_exactly_like_the_program_in_memory() {
    let checked = shipped();
    let catalog = Catalog::new(&checked.workspace);
    for id in ["decide_on_room", "decide_on_objects"] {
        let program = catalog.compile(id).unwrap().program;
        let loaded = ValidProgram::from_json(&program.to_json().unwrap()).unwrap();
        assert_eq!(loaded, program);
        if id == "decide_on_room" {
            for seed in 0..20 {
                assert_eq!(run_room(&program, seed), run_room(&loaded, seed));
            }
        }
    }
}

#[test]
fn the_catalog_assembles_new_gaps_at_run_time() {
    let catalog = Catalog::shipped().unwrap();
    let room = catalog.decision("decide_on_room").unwrap().clone();
    // The shipped heuristic, assembled from Rust values, equals the compiled decision.
    let assembled = catalog
        .assemble("decide_on_room", &room.gap, &room.heuristic)
        .unwrap();
    assert_eq!(
        assembled,
        catalog.compile("decide_on_room").unwrap().program
    );

    // A new gap: three rooms, a threshold on habits, everything left to the compiler.
    let mut gap = room.gap.clone();
    gap.alternatives = satisfice::compiler::manifest::Alternatives::List(vec![
        "attic".into(),
        "cellar".into(),
        "garage".into(),
    ]);
    gap.requirements.quality = vec![satisfice::compiler::manifest::QualityRequirement {
        cue: "/habits".into(),
        rel: QualityRelation::AtLeast,
        value: 0.5,
    }];
    let heuristic: satisfice::compiler::manifest::Heuristic = toml::from_str(
        r#"
update_alternatives = "?"
update_cues = "?"
assess = "?"
aggregate = "?"
order = "?"
take = "?"
accept = "?"
"#,
    )
    .unwrap();
    let program = catalog.assemble("new_room", &gap, &heuristic).unwrap();
    program.validate().unwrap();
    let selection = catalog.select(&gap, &heuristic).unwrap();
    let lib = catalog.library();
    let ids: Vec<&str> = selection
        .slots
        .iter()
        .map(|c| lib.components[c.choice.component].def.id.as_str())
        .collect();
    // A quality requirement with exactly one room: only `satisficing` enforces it, and it
    // needs a TAKE that guarantees one.
    assert_eq!(ids[5], "take_best");
    assert_eq!(ids[6], "satisficing");

    // A gap the library cannot meet is an error value, not a panic: the paper library alone
    // has no TAKE that may take nothing (the literature's `take_k_best` with k = 0 does).
    let paper = satisfice::compiler::check::check_texts_as(
        &satisfice::compiler::shipped::LIBRARY[..1],
        satisfice::compiler::syntax::limits::Limits::default(),
        satisfice::compiler::check::Shipped::OnlyWhenNoneGiven,
    )
    .into_catalog()
    .unwrap();
    let mut impossible = gap.clone();
    impossible.requirements.size = Some(satisfice::compiler::manifest::SizeRequirement {
        rel: SizeRelation::Eq,
        n: 0,
    });
    let err = paper
        .assemble("impossible", &impossible, &heuristic)
        .unwrap_err();
    assert!(chain(&err).contains("no assembly of the library"), "{err}");
}

/// Selects `heuristic` (TOML) for a gap with this size requirement over four alternatives;
/// the chosen component and parameters per slot, as `describe_full` names them.
fn select_for(size: &str, heuristic: &str) -> Vec<String> {
    let catalog = Catalog::shipped().unwrap();
    let gap: Gap = toml::from_str(&format!(
        "alternatives = [\"a\", \"b\", \"c\", \"d\"]\ncues = [{{ id = \"/score\" }}]\n{size}\n"
    ))
    .unwrap();
    let heuristic: satisfice::compiler::manifest::Heuristic = toml::from_str(heuristic).unwrap();
    let selection = catalog.select(&gap, &heuristic).unwrap();
    selection
        .slots
        .iter()
        .map(|c| catalog.library().describe_full(&c.choice))
        .collect()
}

/// Issue #10, item 7: selection prefers the assembly that accepts the most sizes.
#[test]
fn selection_prefers_the_least_strict_admissible_assembly() {
    let pinned = r#"
update_alternatives = "keep"
update_cues = "fetch"
assess = "all_cues"
aggregate = "identity"
order = "lexicographic"
take = { component = "take_best", n = "all_tied" }
accept = "?"
"#;
    // `size eq 3` is admissible for `leq 3` too, but accepts only 3; `leq` accepts 1 to 3.
    let chosen = select_for("requirements.size = { rel = \"leq\", n = 3 }", pinned);
    assert_eq!(chosen[6], "Siz(relation=leq, n=3)");
    let chosen = select_for("requirements.size = { rel = \"geq\", n = 2 }", pinned);
    assert_eq!(chosen[6], "Siz(relation=geq, n=2)");
    // With the relation left open (`"?"`) and one alternative taken, several relations
    // accept the same sizes; the requirement's own relation comes first.
    let take_one = pinned
        .replace(
            "{ component = \"take_best\", n = \"all_tied\" }",
            "{ component = \"take_best\", n = \"one\" }",
        )
        .replace(
            "accept = \"?\"",
            "accept = { component = \"size\", relation = \"?\" }",
        );
    let chosen = select_for("requirements.size = { rel = \"leq\", n = 3 }", &take_one);
    assert_eq!(chosen[6], "Siz(relation=leq, n=3)");
    // With no requirement and the TAKE slot open, taking every alternative tied for best
    // accepts more sizes than taking one.
    let open_take = pinned
        .replace(
            "take = { component = \"take_best\", n = \"all_tied\" }",
            "take = \"?\"",
        )
        .replace("accept = \"?\"", "accept = \"always\"");
    let chosen = select_for("", &open_take);
    assert_eq!(chosen[5], "TB_inf(random_ties=false)");
}

/// Issue #10, item 9: a pin may not override a parameter bound to the gap.
#[test]
fn a_pinned_bound_parameter_is_an_error_value() {
    let catalog = Catalog::shipped().unwrap();
    let gap: Gap = toml::from_str(
        "alternatives = [\"a\", \"b\"]\ncues = [{ id = \"/s\" }]\nrequirements.size = { rel = \"eq\", n = 1 }\n",
    )
    .unwrap();
    let heuristic: satisfice::compiler::manifest::Heuristic = toml::from_str(
        r#"
update_alternatives = "keep"
update_cues = "fetch"
assess = "all_cues"
aggregate = "identity"
order = "lexicographic"
take = "take_best"
accept = { component = "size", n = 2 }
"#,
    )
    .unwrap();
    let err = catalog.assemble("pick", &gap, &heuristic).unwrap_err();
    assert!(
        chain(&err).contains("`size.n` is taken from the gap"),
        "{err}"
    );
}

/// Issue #24, item 3: a bare pin is the component with its declared defaults; only `"?"`
/// leaves a parameter to the compiler.
#[test]
fn a_bare_pin_means_the_declared_defaults() {
    let heuristic = r#"
update_alternatives = "keep"
update_cues = "by_validity"
assess = "all_cues"
aggregate = "identity"
order = "lexicographic"
take = "take_best"
accept = "?"
"#;
    let chosen = select_for("requirements.size = { rel = \"eq\", n = 1 }", heuristic);
    assert_eq!(chosen[0], "K_A(capacity=unlimited)");
    assert_eq!(chosen[1], "by_validity(reuse=false, iter_add=1)");
    assert_eq!(chosen[5], "TB_1(random_ties=false)");
    // `"?"` opens a parameter again: the compiler may then pick another value.
    let open = heuristic.replace(
        "update_cues = \"by_validity\"",
        "update_cues = { component = \"by_validity\", reuse = \"?\", iter_add = \"?\" }",
    );
    let chosen = select_for("requirements.size = { rel = \"eq\", n = 1 }", &open);
    assert!(chosen[1].starts_with("by_validity("), "{}", chosen[1]);
    // A bare `size` is `relation = eq`: under `leq 3` it accepts exactly 3.
    let size = heuristic
        .replace(
            "take = \"take_best\"",
            "take = { component = \"take_best\", n = \"all_tied\" }",
        )
        .replace("accept = \"?\"", "accept = \"size\"");
    let chosen = select_for("requirements.size = { rel = \"leq\", n = 3 }", &size);
    assert_eq!(chosen[6], "Siz(relation=eq, n=3)");
}

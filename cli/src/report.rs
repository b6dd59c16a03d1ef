//! What `enumerate`, `run` and `explain` print, as data and as text.
//!
//! Each report is a serialisable struct (the `--format json` output) built from the compiler's
//! library model and selections, and a plain-text rendering of it for people. Nothing here
//! prints: the commands do.

use serde::Serialize;

use satisfice_engine::{OwnedDecision, Trace, TraceEvent};

use satisfice_compiler::diagnostic::number;
use satisfice_compiler::manifest::{DecisionManifest, Gap, Slot};
use satisfice_compiler::model::{Choice, Library, SizeSet, required_sizes};
use satisfice_compiler::search::{Flow, Requirement, census, full_domains, search};
use satisfice_compiler::select::{Plan, SelectError, Selection, Why};
use satisfice_engine::Program;

/// The figures of a space of assemblies: one loaded library's, or all of them together.
#[derive(Clone, Debug, Serialize)]
pub struct LibraryReport {
    /// The library's name; `None` for all loaded libraries together.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub name: Option<String>,
    /// Per slot: its name, how many choices it has and its components.
    pub slots: Vec<SlotReport>,
    /// Valid assemblies.
    pub assemblies: u64,
    /// Parameters the library declares.
    pub declared_params: usize,
    /// The most parameters active in one assembly.
    pub max_active_params: usize,
}

/// One slot of [`LibraryReport`].
#[derive(Clone, Debug, Serialize)]
pub struct SlotReport {
    /// The slot.
    pub slot: String,
    /// Choices (component and parameter values) for the slot.
    pub choices: usize,
    /// Its components, in library order.
    pub components: Vec<String>,
}

/// A decision's figures.
#[derive(Clone, Debug, Serialize)]
pub struct DecisionReport {
    /// The decision's id.
    pub id: String,
    /// Its requirement in words.
    pub requirement: String,
    /// Assemblies of the whole library admissible for its gap.
    pub admissible: u64,
    /// Admissible assemblies under its pins.
    pub admissible_with_pins: u64,
    /// Per loaded library: the assemblies of its components alone admissible for the gap.
    pub admissible_by_library: Vec<LibraryCount>,
}

/// A figure of one library.
#[derive(Clone, Debug, Serialize)]
pub struct LibraryCount {
    /// The library's name.
    pub library: String,
    /// The figure.
    pub count: u64,
}

/// The output of `satisfice enumerate`.
#[derive(Clone, Debug, Serialize)]
pub struct EnumerateReport {
    /// Each loaded library on its own, in library order.
    pub libraries: Vec<LibraryReport>,
    /// All loaded libraries together: the space the compiler selects from.
    pub library: LibraryReport,
    /// The decisions.
    pub decisions: Vec<DecisionReport>,
    /// For one decision: its admissible assemblies under its pins, in the paper's names, up to
    /// the limit.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub assemblies: Option<AssemblyList>,
}

/// Listed assemblies.
#[derive(Clone, Debug, Serialize)]
pub struct AssemblyList {
    /// The decision.
    pub decision: String,
    /// How many there are in all.
    pub total: u64,
    /// The first ones, each as one name per slot.
    pub listed: Vec<Vec<String>>,
}

/// A gap's requirement in words.
pub fn requirement_text(gap: &Gap) -> String {
    let mut parts = Vec::new();
    if let Some(sizes) = required_sizes(gap) {
        if sizes != SizeSet::ALL {
            parts.push(format!("size {}", sizes.describe()));
        }
    }
    for q in &gap.requirements.quality {
        parts.push(format!("{} {} {}", q.cue, q.rel.symbol(), number(q.value)));
    }
    if parts.is_empty() {
        "none".to_owned()
    } else {
        parts.join(", ")
    }
}

/// Builds the `enumerate` report. `listing` names a decision whose admissible assemblies are
/// listed, up to `limit`. An error names the decision it is about (empty for the library).
pub fn enumerate(
    lib: &Library,
    decisions: &[&DecisionManifest],
    listing: Option<&DecisionManifest>,
    limit: usize,
) -> Result<EnumerateReport, Box<(String, SelectError)>> {
    let options = lib
        .options(None)
        .map_err(|e| Box::new((String::new(), SelectError::Model(e))))?;
    let domains = full_domains(&options);
    let library = space_report(lib, &domains, None);
    let libraries = (0..lib.libraries.len())
        .map(|k| space_report(lib, &only(lib, &domains, k), Some(k)))
        .collect();
    let mut reports = Vec::new();
    for d in decisions {
        let (admissible, admissible_with_pins) =
            admissible_counts(lib, d).map_err(|e| Box::new((d.id.clone(), e)))?;
        let options = lib
            .options(d.gap.requirements.size)
            .map_err(|e| Box::new((d.id.clone(), SelectError::Model(e))))?;
        let requirement = satisfice_compiler::select::requirement_of(&d.gap)
            .map_err(|e| Box::new((d.id.clone(), e)))?;
        let full = full_domains(&options);
        let admissible_by_library = lib
            .libraries
            .iter()
            .enumerate()
            .map(|(k, name)| LibraryCount {
                library: name.clone(),
                count: census(lib, &only(lib, &full, k), &requirement).admissible,
            })
            .collect();
        reports.push(DecisionReport {
            id: d.id.clone(),
            requirement: requirement_text(&d.gap),
            admissible,
            admissible_with_pins,
            admissible_by_library,
        });
    }
    let assemblies = match listing {
        Some(d) => {
            let plan =
                Plan::new(lib, &d.gap, &d.heuristic).map_err(|e| Box::new((d.id.clone(), e)))?;
            let domains: [Vec<&satisfice_compiler::model::Choice>; 7] =
                std::array::from_fn(|s| plan.slot(s).iter().map(|c| &c.choice).collect());
            let mut listed = Vec::new();
            let mut total = 0u64;
            search(lib, &domains, |a| {
                if plan.requirement.admits(a) {
                    total += 1;
                    if listed.len() < limit {
                        listed.push(a.iter().map(|c| lib.describe(c)).collect());
                    }
                }
                Flow::Continue
            });
            Some(AssemblyList {
                decision: d.id.clone(),
                total,
                listed,
            })
        }
        None => None,
    };
    Ok(EnumerateReport {
        libraries,
        library,
        decisions: reports,
        assemblies,
    })
}

/// The choices of `domains` whose component library `k` declares.
fn only<'c>(lib: &Library, domains: &[Vec<&'c Choice>; 7], k: usize) -> [Vec<&'c Choice>; 7] {
    std::array::from_fn(|s| {
        domains[s]
            .iter()
            .copied()
            .filter(|c| {
                lib.components
                    .get(c.component)
                    .is_some_and(|m| m.library == k)
            })
            .collect()
    })
}

/// The figures of a space: all loaded libraries (`library` = `None`) or library `k`'s
/// components alone.
fn space_report(
    lib: &Library,
    domains: &[Vec<&Choice>; 7],
    library: Option<usize>,
) -> LibraryReport {
    let all = census(lib, domains, &Requirement::NONE);
    let ours =
        |c: usize| library.is_none_or(|k| lib.components.get(c).is_some_and(|m| m.library == k));
    LibraryReport {
        name: library.and_then(|k| lib.libraries.get(k).cloned()),
        slots: Slot::ALL
            .iter()
            .enumerate()
            .map(|(i, slot)| SlotReport {
                slot: slot.as_str().to_owned(),
                choices: all.per_slot[i],
                components: lib.by_slot[i]
                    .iter()
                    .filter(|&&c| ours(c))
                    .filter_map(|&c| lib.components.get(c).map(|m| m.def.id.clone()))
                    .collect(),
            })
            .collect(),
        assemblies: all.total,
        declared_params: lib
            .components
            .iter()
            .enumerate()
            .filter(|(c, _)| ours(*c))
            .map(|(_, m)| m.def.params.len())
            .sum(),
        max_active_params: all.max_active_params,
    }
}

/// The `enumerate` report as text.
pub fn render_enumerate(r: &EnumerateReport) -> String {
    let mut out = String::new();
    let product = |l: &LibraryReport| -> String {
        let counts: Vec<String> = l.slots.iter().map(|s| s.choices.to_string()).collect();
        counts.join(" x ")
    };
    let several = r.libraries.len() > 1;
    if several {
        for l in &r.libraries {
            let empty: Vec<&str> = l
                .slots
                .iter()
                .filter(|s| s.choices == 0)
                .map(|s| s.slot.as_str())
                .collect();
            let alone = if empty.is_empty() {
                String::new()
            } else {
                format!(
                    "; it fills no {}, so it assembles only with another library",
                    empty.join(", ")
                )
            };
            out.push_str(&format!(
                "library {}: {} assemblies ({}){alone}\n",
                l.name.as_deref().unwrap_or("?"),
                l.assemblies,
                product(l)
            ));
        }
    }
    out.push_str(&format!(
        "{}: {} assemblies ({})\n",
        if several { "all libraries" } else { "library" },
        r.library.assemblies,
        product(&r.library)
    ));
    out.push_str(&format!(
        "parameters: {} declared, at most {} active in one assembly\n\n",
        r.library.declared_params, r.library.max_active_params
    ));
    out.push_str(&format!("  {:<20} {:>7}  components\n", "slot", "choices"));
    for s in &r.library.slots {
        out.push_str(&format!(
            "  {:<20} {:>7}  {}\n",
            s.slot,
            s.choices,
            s.components.join(", ")
        ));
    }
    if !r.decisions.is_empty() {
        let names: Vec<&str> = if several {
            r.libraries
                .iter()
                .filter_map(|l| l.name.as_deref())
                .collect()
        } else {
            Vec::new()
        };
        let mut header = format!(
            "\n  {:<20} {:<24} {:>10} {:>10}",
            "decision", "requirement", "admissible", "with pins"
        );
        for n in &names {
            header.push_str(&format!(" {:>16}", format!("{n} only")));
        }
        out.push_str(&header);
        out.push('\n');
        for d in &r.decisions {
            let mut line = format!(
                "  {:<20} {:<24} {:>10} {:>10}",
                d.id, d.requirement, d.admissible, d.admissible_with_pins
            );
            if several {
                for c in &d.admissible_by_library {
                    line.push_str(&format!(" {:>16}", c.count));
                }
            }
            out.push_str(&line);
            out.push('\n');
        }
    }
    if let Some(list) = &r.assemblies {
        out.push_str(&format!(
            "\nadmissible assemblies of {} with its pins: {} (showing {}; parameters at their default are not shown)\n",
            list.decision,
            list.total,
            list.listed.len()
        ));
        for (i, a) in list.listed.iter().enumerate() {
            out.push_str(&format!("  {:>4}  {}\n", i + 1, a.join("  ")));
        }
    }
    out
}

/// The output of `satisfice run`. An accepted run has `choice`; a rejected one has no
/// `choice`, but `last_choice` (what the last iteration took, often nothing) and `reason`.
#[derive(Clone, Debug, Serialize, schemars::JsonSchema)]
pub struct RunReport {
    /// The decision.
    pub decision: String,
    /// The seed.
    pub seed: u64,
    /// Whether the choice was accepted.
    pub accepted: bool,
    /// The accepted choice, by name.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub choice: Option<Vec<String>>,
    /// For a rejected run: the last choice taken, by name, which was not accepted.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub last_choice: Option<Vec<String>>,
    /// Iterations.
    pub iterations: u32,
    /// Nested decisions run.
    pub nested_runs: u32,
    /// Why it was rejected.
    pub reason: Option<Reason>,
    /// For a rejected run with a last choice: the requirement that choice failed.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub unmet: Option<UnmetReport>,
}

/// What a rejected run's last choice failed: the engine's finding and the same in words,
/// with alternatives and cues by name.
#[derive(Clone, Debug, Serialize, schemars::JsonSchema)]
pub struct UnmetReport {
    /// The finding (`size`, `empty` or `quality`, with its numbers; indices into the gap).
    #[serde(flatten)]
    pub unmet: satisfice_engine::Unmet,
    /// In words.
    pub text: String,
}

/// Why a run was rejected: a stable code and the message.
#[derive(Clone, Debug, Serialize, schemars::JsonSchema)]
pub struct Reason {
    /// `no_alternatives`, `no_cues`, `iteration_limit`, `repeats`, `cue_failed`,
    /// `nesting_too_deep`, `component_failed`, `guarantee_broken` or `malformed`.
    pub code: String,
    /// What happened, in words.
    pub message: String,
}

impl RunReport {
    /// A report of a decision's outcome; `names` and `cues` name the entry gap's alternatives
    /// and cues by index.
    pub fn new(
        decision: &str,
        seed: u64,
        names: &[String],
        cues: &[String],
        d: &OwnedDecision,
    ) -> RunReport {
        let named: Vec<String> = d
            .choice
            .iter()
            .map(|&a| {
                names
                    .get(a as usize)
                    .cloned()
                    .unwrap_or_else(|| a.to_string())
            })
            .collect();
        let (choice, last_choice) = if d.accepted {
            (Some(named), None)
        } else {
            (None, Some(named))
        };
        RunReport {
            decision: decision.to_owned(),
            seed,
            accepted: d.accepted,
            choice,
            last_choice,
            iterations: d.iterations,
            nested_runs: d.nested_runs,
            reason: d.reason.as_ref().map(|r| Reason {
                code: r.code().to_owned(),
                message: r.to_string(),
            }),
            unmet: d.unmet.map(|unmet| UnmetReport {
                unmet,
                text: unmet.describe(
                    |a| {
                        names
                            .get(a as usize)
                            .cloned()
                            .unwrap_or_else(|| format!("alternative {a}"))
                    },
                    |j| {
                        cues.get(j as usize)
                            .cloned()
                            .unwrap_or_else(|| format!("cue {j}"))
                    },
                ),
            }),
        }
    }
}

/// The `run` report as text.
pub fn render_run(r: &RunReport) -> String {
    let verdict = if r.accepted { "accepted" } else { "rejected" };
    let mut out = format!(
        "{}: {verdict} after {} iteration{} (seed {})\n",
        r.decision,
        r.iterations,
        if r.iterations == 1 { "" } else { "s" },
        r.seed
    );
    if let Some(reason) = &r.reason {
        out.push_str(&format!("reason: {} ({})\n", reason.message, reason.code));
    }
    let list = |names: &[String]| {
        if names.is_empty() {
            "(none)".to_owned()
        } else {
            names.join(", ")
        }
    };
    if let Some(choice) = &r.choice {
        out.push_str(&format!("choice: {}\n", list(choice)));
    }
    if let Some(last) = &r.last_choice {
        out.push_str(&format!("last choice, not accepted: {}\n", list(last)));
    }
    if let Some(unmet) = &r.unmet {
        out.push_str(&format!("it failed: {}\n", unmet.text));
    }
    if r.nested_runs > 0 {
        out.push_str(&format!("meta-decisions run: {}\n", r.nested_runs));
    }
    out
}

fn why_text(why: Why, d: &DecisionManifest) -> String {
    match why {
        Why::Pinned => "pinned".to_owned(),
        Why::Preferred(i) => format!(
            "preference {} ({})",
            i + 1,
            d.heuristic
                .prefer
                .get(i)
                .map(choice_text)
                .unwrap_or_default()
        ),
        Why::Default => "most progress, then widest admissible, first in library order".to_owned(),
        Why::Measured => "scored best on the data (accuracy, then effort)".to_owned(),
    }
}

fn choice_text(c: &satisfice_compiler::manifest::SlotChoice) -> String {
    match c {
        satisfice_compiler::manifest::SlotChoice::Name(n) => n.clone(),
        satisfice_compiler::manifest::SlotChoice::Pinned(p) => {
            let mut parts: Vec<String> =
                p.params.iter().map(|(k, v)| format!("{k} = {v}")).collect();
            if let Some(d) = &p.decision {
                parts.insert(0, format!("decision = \"{d}\""));
            }
            if parts.is_empty() {
                p.component.clone()
            } else {
                format!("{} with {}", p.component, parts.join(", "))
            }
        }
    }
}

/// How a decision's assembly was picked, slot by slot (the `explain` report's core).
#[derive(Clone, Debug, Serialize, schemars::JsonSchema)]
pub struct SelectionReport {
    /// The decision.
    pub decision: String,
    /// Its name in the paper, if any.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub name: Option<String>,
    /// Its requirement in words.
    pub requirement: String,
    /// The assembly in the paper's names, every parameter shown.
    pub assembly: Vec<String>,
    /// What the assembly does after a rejected iteration, in words.
    pub after_rejection: String,
    /// The sizes of choice the assembly can accept (the intersection of its components' size
    /// guarantees), in words.
    pub accepts_sizes: String,
    /// Per slot: the component and why.
    pub slots: Vec<SlotPick>,
    /// Preferences (1-based, as written) that matched no admissible assembly.
    pub unmatched_preferences: Vec<usize>,
}

/// One slot of a [`SelectionReport`].
#[derive(Clone, Debug, Serialize, schemars::JsonSchema)]
pub struct SlotPick {
    /// The slot.
    pub slot: String,
    /// The component.
    pub component: String,
    /// Every parameter a manifest can set, with its value, in the library's order.
    pub params: serde_json::Map<String, serde_json::Value>,
    /// Parameters taken from the gap (such as `size.n`), with their values.
    pub from_gap: serde_json::Map<String, serde_json::Value>,
    /// For a meta-decision component, the decision it runs.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub runs: Option<String>,
    /// Why the slot got it.
    pub why: String,
}

/// The selection reports of a compiled program's decisions.
pub fn selection_reports(
    lib: &Library,
    decisions: &[(&DecisionManifest, &Selection)],
) -> Vec<SelectionReport> {
    decisions
        .iter()
        .map(|(d, selection)| SelectionReport {
            decision: d.id.clone(),
            name: d.name.clone(),
            requirement: requirement_text(&d.gap),
            assembly: selection
                .slots
                .iter()
                .map(|c| lib.describe_full(&c.choice))
                .collect(),
            after_rejection: satisfice_compiler::progress::of_assembly(
                &std::array::from_fn(|s| &selection.slots[s].choice),
                satisfice_compiler::progress::has_validities(&d.gap),
            )
            .describe()
            .to_owned(),
            accepts_sizes: satisfice_compiler::search::sizes_of(&std::array::from_fn(|s| {
                &selection.slots[s].choice
            }))
            .describe(),
            slots: Slot::ALL
                .iter()
                .zip(&selection.slots)
                .zip(&selection.why)
                .map(|((slot, c), why)| {
                    let def = lib.components.get(c.choice.component).map(|m| &m.def);
                    let mut params = serde_json::Map::new();
                    let mut from_gap = serde_json::Map::new();
                    for (p, v) in def
                        .map(|d| d.params.as_slice())
                        .unwrap_or_default()
                        .iter()
                        .zip(&c.choice.values)
                    {
                        let into = if p.bind.is_some() {
                            &mut from_gap
                        } else {
                            &mut params
                        };
                        into.insert(
                            p.name.clone(),
                            serde_json::to_value(v).unwrap_or(serde_json::Value::Null),
                        );
                    }
                    SlotPick {
                        slot: slot.as_str().to_owned(),
                        component: def.map_or_else(|| "?".to_owned(), |d| d.id.clone()),
                        params,
                        from_gap,
                        runs: c.nested.clone(),
                        why: why_text(*why, d),
                    }
                })
                .collect(),
            unmatched_preferences: selection.unmatched.iter().map(|i| i + 1).collect(),
        })
        .collect()
}

/// Why each slot of each decision of a compiled program got its component, as text.
pub fn render_selection(reports: &[SelectionReport]) -> String {
    let mut out = String::new();
    for (k, r) in reports.iter().enumerate() {
        if k > 0 {
            out.push('\n');
        }
        let name = r
            .name
            .as_deref()
            .map(|n| format!(" ({n})"))
            .unwrap_or_default();
        out.push_str(&format!(
            "{}{name}: requirement {}\n",
            r.decision, r.requirement
        ));
        out.push_str(&format!("  assembly: {}\n", r.assembly.join("  ")));
        out.push_str(&format!("  accepts choices of size {}\n", r.accepts_sizes));
        out.push_str(&format!("  after a rejection: {}\n", r.after_rejection));
        for pick in &r.slots {
            let pairs = |m: &serde_json::Map<String, serde_json::Value>| -> Vec<String> {
                m.iter().map(|(k, v)| format!("{k} = {v}")).collect()
            };
            // As a manifest would pin it.
            let mut form = if pick.params.is_empty() {
                format!("\"{}\"", pick.component)
            } else {
                format!(
                    "{{ component = \"{}\", {} }}",
                    pick.component,
                    pairs(&pick.params).join(", ")
                )
            };
            if !pick.from_gap.is_empty() {
                form.push_str(&format!(
                    " with {} from the gap",
                    pairs(&pick.from_gap).join(", ")
                ));
            }
            if let Some(n) = &pick.runs {
                form.push_str(&format!(" running `{n}`"));
            }
            out.push_str(&format!(
                "  {:<20} {form}\n  {:<20}   {}\n",
                pick.slot, "", pick.why
            ));
        }
        for i in &r.unmatched_preferences {
            out.push_str(&format!(
                "  preference {i} matched no admissible assembly\n"
            ));
        }
    }
    out
}

/// The output of `satisfice explain`.
#[derive(Clone, Debug, Serialize, schemars::JsonSchema)]
pub struct ExplainReport {
    /// The decision.
    pub decision: String,
    /// The libraries loaded, by name, in their order.
    pub libraries: Vec<String>,
    /// Admissible assemblies of the whole library for its gap.
    pub admissible: u64,
    /// Admissible assemblies under its pins.
    pub admissible_with_pins: u64,
    /// How each decision of the program (the entry first) was assembled.
    pub selections: Vec<SelectionReport>,
    /// How selection used data (given with `--data`, or the decision's sample), if any.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub measurement: Option<MeasurementReport>,
    /// The run on data, if data was given.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub run: Option<ExplainRun>,
}

/// How selection used data: the entry decision's assemblies measured on it, or why not.
#[derive(Clone, Debug, Serialize, schemars::JsonSchema)]
pub struct MeasurementReport {
    /// `measured`, `not_needed` (every slot had one candidate) or `unusable` (the data cannot
    /// be a sample; selection used the static order).
    pub status: String,
    /// The selected assembly's mean relative accuracy against the weighted additive rule.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub accuracy: Option<f64>,
    /// Its mean effort per run, in elementary information operations.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub effort: Option<f64>,
    /// The share of its runs that ended accepted.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub accepted: Option<f64>,
    /// Admissible assemblies selection chose among (preferences applied).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub admissible: Option<usize>,
    /// Admissible assemblies measured (before preferences).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub measured: Option<usize>,
    /// Behaviour classes run, one assembly of each.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub evaluated: Option<usize>,
    /// Runs per class: the data and its resampled copies.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub runs: Option<usize>,
    /// Why the data could not be used.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub reason: Option<String>,
}

impl MeasurementReport {
    /// The report of a measurement.
    pub fn new(m: &satisfice_compiler::catalog::Measurement) -> MeasurementReport {
        use satisfice_compiler::catalog::Measurement;
        let mut r = MeasurementReport {
            status: String::new(),
            accuracy: None,
            effort: None,
            accepted: None,
            admissible: None,
            measured: None,
            evaluated: None,
            runs: None,
            reason: None,
        };
        match m {
            Measurement::NotNeeded => r.status = "not_needed".into(),
            Measurement::Unusable(e) => {
                r.status = "unusable".into();
                r.reason = Some(e.clone());
            }
            Measurement::Measured(m) => {
                r.status = "measured".into();
                r.accuracy = Some(m.score.accuracy);
                r.effort = Some(m.score.effort);
                r.accepted = Some(m.score.accepted);
                r.admissible = Some(m.admissible);
                r.measured = Some(m.measured);
                r.evaluated = Some(m.evaluated);
                r.runs = Some(m.runs);
            }
        }
        r
    }

    /// The report in words, one line.
    pub fn render(&self) -> String {
        match self.status.as_str() {
            "measured" => format!(
                "selection measured on the data: relative accuracy {:.3} against the weighted additive rule, {:.1} elementary operations per run, {:.0}% of runs accepted; the best of {} admissible assemblies{} ({} measured in {} behaviour classes, {} runs each)\n",
                self.accuracy.unwrap_or(0.0),
                self.effort.unwrap_or(0.0),
                100.0 * self.accepted.unwrap_or(0.0),
                self.admissible.unwrap_or(0),
                if self.admissible == self.measured {
                    ""
                } else {
                    " under the preferences"
                },
                self.measured.unwrap_or(0),
                self.evaluated.unwrap_or(0),
                self.runs.unwrap_or(0),
            ),
            "unusable" => format!(
                "selection without data: {}\n",
                self.reason
                    .as_deref()
                    .unwrap_or("the data cannot be a sample")
            ),
            _ => String::new(),
        }
    }
}

/// The run part of [`ExplainReport`].
#[derive(Clone, Debug, Serialize, schemars::JsonSchema)]
pub struct ExplainRun {
    /// The outcome.
    pub outcome: RunReport,
    /// Every step, as the engine reported it.
    pub trace: Trace,
}

/// Admissible counts for `explain`'s header: the whole library's, and under the pins.
pub fn admissible_counts(lib: &Library, d: &DecisionManifest) -> Result<(u64, u64), SelectError> {
    let options = lib
        .options(d.gap.requirements.size)
        .map_err(SelectError::Model)?;
    let plan = Plan::new(lib, &d.gap, &d.heuristic)?;
    let full = census(lib, &full_domains(&options), &plan.requirement).admissible;
    Ok((full, plan.census(lib).admissible))
}

/// A traced run of the entry decision as tables, one per iteration.
pub fn render_trace(program: &Program, alternatives: &[String], trace: &Trace) -> String {
    let entry = program.subprograms.first();
    let cue_names: Vec<String> = entry
        .map(|s| s.gap.cues.iter().map(|c| c.name.clone()).collect())
        .unwrap_or_default();
    let mut out = String::new();
    let mut c: Vec<u32> = Vec::new();
    let mut w: Vec<u32> = Vec::new();
    let mut m: Vec<Vec<f64>> = Vec::new();
    let mut e: Vec<Vec<f64>> = Vec::new();
    let mut ranks: Vec<u32> = Vec::new();
    let mut taken: Vec<u32> = Vec::new();
    let mut nested: Vec<String> = Vec::new();
    let name = |a: u32| {
        alternatives
            .get(a as usize)
            .cloned()
            .unwrap_or_else(|| a.to_string())
    };
    for event in &trace.events {
        match event {
            TraceEvent::Iteration {
                depth: 0,
                iteration,
            } => {
                out.push_str(&format!("iteration {iteration}\n"));
                nested.clear();
            }
            TraceEvent::Finish {
                depth: 1,
                accepted,
                iterations,
                reason,
            } => nested.push(if *accepted {
                format!("chosen by a meta-decision in {iterations} iteration(s)")
            } else {
                format!(
                    "the meta-decision was rejected: {}",
                    reason.as_ref().map(ToString::to_string).unwrap_or_default()
                )
            }),
            TraceEvent::Alternatives {
                depth: 0,
                choice_set,
            } => c = choice_set.clone(),
            TraceEvent::Cues {
                depth: 0,
                working_set,
            } => {
                w = working_set.clone();
                let names: Vec<&str> = w
                    .iter()
                    .filter_map(|&j| cue_names.get(j as usize).map(String::as_str))
                    .collect();
                let note = nested.pop().map(|n| format!(" ({n})")).unwrap_or_default();
                out.push_str(&format!(
                    "  cues: {}{note}\n",
                    if names.is_empty() {
                        "(none)".to_owned()
                    } else {
                        names.join(", ")
                    }
                ));
            }
            TraceEvent::Assessed { depth: 0, matrix } => m = matrix.clone(),
            TraceEvent::Aggregated { depth: 0, matrix } => e = matrix.clone(),
            TraceEvent::Ordered { depth: 0, ranks: r } => ranks = r.clone(),
            TraceEvent::Taken { depth: 0, choice } => taken = choice.clone(),
            TraceEvent::Accept { depth: 0, accepted } => {
                out.push_str(&table(&c, &w, &cue_names, &m, &e, &ranks, &taken, &name));
                out.push_str(&format!(
                    "  accept: {} ({} taken)\n",
                    if *accepted { "yes" } else { "no" },
                    taken.len()
                ));
            }
            TraceEvent::Finish {
                depth: 0,
                accepted,
                reason,
                iterations,
            } => {
                if trace.omitted_iterations > 0 {
                    out.push_str(&format!(
                        "... {} more iteration(s), not shown\n",
                        trace.omitted_iterations
                    ));
                }
                out.push_str(&format!(
                    "{} after {iterations} iteration(s){}\n",
                    if *accepted { "accepted" } else { "rejected" },
                    reason
                        .as_ref()
                        .map(|r| format!(": {r}"))
                        .unwrap_or_default()
                ));
            }
            _ => {}
        }
    }
    out
}

#[allow(clippy::too_many_arguments)]
fn table(
    c: &[u32],
    w: &[u32],
    cue_names: &[String],
    m: &[Vec<f64>],
    e: &[Vec<f64>],
    ranks: &[u32],
    taken: &[u32],
    name: &dyn Fn(u32) -> String,
) -> String {
    let mut header: Vec<String> = vec!["alternative".to_owned()];
    header.extend(
        w.iter()
            .map(|&j| cue_names.get(j as usize).cloned().unwrap_or_default()),
    );
    let e_cols = e.first().map_or(0, Vec::len);
    let identity = m == e;
    if !identity {
        header.extend((1..=e_cols).map(|k| format!("E{k}")));
    }
    header.push("rank".to_owned());
    header.push("taken".to_owned());
    let mut rows: Vec<Vec<String>> = vec![header];
    for (i, &a) in c.iter().enumerate() {
        let mut row = vec![name(a)];
        row.extend(m.get(i).into_iter().flatten().map(|v| number(*v)));
        if !identity {
            row.extend(e.get(i).into_iter().flatten().map(|v| number(*v)));
        }
        row.push(ranks.get(i).map(ToString::to_string).unwrap_or_default());
        row.push(if taken.contains(&a) { "yes" } else { "" }.to_owned());
        rows.push(row);
    }
    let cols = rows.iter().map(Vec::len).max().unwrap_or(0);
    let widths: Vec<usize> = (0..cols)
        .map(|j| {
            rows.iter()
                .map(|r| r.get(j).map_or(0, |s| s.chars().count()))
                .max()
                .unwrap_or(0)
        })
        .collect();
    let mut out = String::new();
    for row in rows {
        let cells: Vec<String> = row
            .iter()
            .enumerate()
            .map(|(j, s)| format!("{s:<width$}", width = widths.get(j).copied().unwrap_or(0)))
            .collect();
        out.push_str(&format!("    {}\n", cells.join("  ").trim_end()));
    }
    out
}

/// What `satisfice run --format json` and `satisfice explain --format json` print: a run's
/// report, or an explanation (whose `run`, with data, holds the same run report and the
/// trace). One schema, `schemas/run.schema.json`, documents both.
#[derive(Clone, Debug, Serialize, schemars::JsonSchema)]
#[serde(untagged)]
#[schemars(title = "RunOrExplainReport")]
pub enum RunOrExplain {
    /// `satisfice run --format json`.
    Run(RunReport),
    /// `satisfice explain --format json`.
    Explain(Box<ExplainReport>),
}

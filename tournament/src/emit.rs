//! The winner handed back to the compiler: a decision manifest that pins a tournament's best
//! assembly, for a gap whose alternatives the host supplies (the two objects to compare) and
//! whose cues carry the validities and weights fitted on all objects. `satisfice check`
//! accepts it and `satisfice compile` compiles it, which closes the paper's selection loop:
//! the robot runs what the evaluation chose.

use satisfice_compiler::Catalog;
use satisfice_compiler::manifest::Slot;
use satisfice_compiler::model::Candidate;
use satisfice_compiler::output::toml_string;

use crate::fit::Fit;
use crate::report::{FieldResult, Mode, Report};

/// How an emitted manifest begins, so that a later run knows it may replace the file.
pub const MARK: &str = "# Written by `satisfice tournament`";

/// A decision id from an environment's name: lower case, runs of other characters as `_`,
/// never starting with a digit.
pub fn decision_id(name: &str) -> String {
    let mut id = String::new();
    for c in name.chars() {
        if c.is_ascii_alphanumeric() {
            id.push(c.to_ascii_lowercase());
        } else if !id.ends_with('_') {
            id.push('_');
        }
    }
    let id = id.trim_matches('_').to_owned();
    match id.chars().next() {
        None => "tournament_winner".to_owned(),
        Some(c) if c.is_ascii_digit() => format!("env_{id}"),
        Some(_) => id,
    }
}

/// The manifest for `winner` (an assembly of `catalog`'s library, `slots`), fitted as `fit`
/// says, its loop bounded by `max_iterations`.
pub fn decision(
    catalog: &Catalog,
    report: &Report,
    fit: &Fit,
    winner: &FieldResult,
    slots: &[Candidate; 7],
    max_iterations: u32,
) -> String {
    let lib = catalog.library();
    let id = decision_id(&report.environment.name);
    let mode = match report.mode {
        Mode::Fit => "fitted on all objects".to_owned(),
        Mode::Cv => format!("cross-validated over {} repeats", report.repeats),
    };
    let mut out = String::new();
    out.push_str(&format!(
        "{MARK} (seed {}): the best of {} assemblies of {} on\n",
        report.seed,
        report.assemblies,
        report.libraries.join(" + ")
    ));
    out.push_str(&format!(
        "# {}, {:.2}% of {} pairs right ({}), looking up {:.2} cues per pair.\n",
        report.environment.name, winner.accuracy, report.environment.pairs, mode, winner.frugality
    ));
    out.push_str(
        "# The host supplies the two objects to compare as the alternatives, and each cue's\n\
         # values as its comment says (oriented so that larger predicts a larger criterion;\n\
         # 0 for both objects when either value is missing).\n",
    );
    out.push_str("kind = \"decision\"\n");
    out.push_str(&format!("id = {}\n", toml_string(&id)));
    out.push_str(&format!(
        "name = {}\n",
        toml_string(&format!("{} (tournament winner)", report.environment.name))
    ));
    out.push_str(&format!(
        "summary = {}\n\n",
        toml_string(&format!(
            "Which of two objects of {} has the larger criterion",
            report.environment.name
        ))
    ));
    out.push_str("[gap]\nalternatives = { from = \"host\" }\ncues = [\n");
    for c in &fit.cues {
        let mut about = String::new();
        match c.median {
            Some(m) => about.push_str(&format!("1 if {} is above {m}, else 0", c.name)),
            None => about.push_str(&c.name),
        }
        if c.reversed {
            about = format!("minus ({about}): the column is reversed");
        }
        out.push_str(&format!(
            "  {{ id = {}, validity = {:?}, weight = {:?}, about = {} }},\n",
            toml_string(&format!("/{}", c.name)),
            c.validity,
            c.weight,
            toml_string(&about)
        ));
    }
    out.push_str("]\n\n[heuristic]\n");
    for (slot, candidate) in Slot::ALL.iter().zip(slots) {
        let mut form = lib.full_manifest_form(&candidate.choice);
        if let Some(nested) = &candidate.nested {
            form = with_decision(&form, nested);
        }
        out.push_str(&format!("{} = {form}\n", slot.as_str()));
    }
    out.push_str(&format!("max_iterations = {max_iterations}\n"));
    out
}

/// A pinned component's form with its nested decision named.
fn with_decision(form: &str, nested: &str) -> String {
    let decision = format!("decision = {}", toml_string(nested));
    match form.strip_suffix(" }") {
        Some(open) => format!("{open}, {decision} }}"),
        None => format!("{{ component = {form}, {decision} }}"),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ids_are_identifiers() {
        assert_eq!(decision_id("ATM"), "atm");
        assert_eq!(decision_id("land rent (1980)"), "land_rent_1980");
        assert_eq!(decision_id("1999"), "env_1999");
        assert_eq!(decision_id("--"), "tournament_winner");
    }

    #[test]
    fn nested_decisions_are_named() {
        assert_eq!(
            with_decision("\"ttb\"", "ttb"),
            "{ component = \"ttb\", decision = \"ttb\" }"
        );
        assert_eq!(
            with_decision("{ component = \"f\", reuse = true }", "d"),
            "{ component = \"f\", reuse = true, decision = \"d\" }"
        );
    }
}

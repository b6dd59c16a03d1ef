//! Decision manifests: the gap (unique alternatives and cues, requirements on real cues,
//! meta cues only in meta-decisions) and the heuristic (components in their slots, parameter
//! values in their domains, holes where they may stand, nested decisions that exist).

use super::*;
use crate::manifest::SizeRelation;

impl Cx<'_> {
    /// Checks one decision; true when it is usable.
    pub(super) fn check_decision(
        &mut self,
        ws: &Workspace,
        d: &Located<DecisionManifest>,
        names: &[String],
    ) -> bool {
        let before = self.diags.len();
        let file = d.file;
        let dec = &d.item;
        let gap = Path::root().key("gap");
        self.check_visible(file, &Path::root().key("id"), &dec.id, "decision id");

        if let Alternatives::List(list) = &dec.gap.alternatives {
            self.check_unique(
                file,
                &gap.key("alternatives"),
                list.iter().map(String::as_str),
                None,
                "alternative",
            );
        }
        self.check_unique(
            file,
            &gap.key("cues"),
            dec.gap.cues.iter().map(|c| c.id.as_str()),
            Some("id"),
            "cue",
        );
        // A meta-decision reads only meta cues, and only a meta-decision has alternatives
        // whose meta data (a cue's validity) a meta cue can read.
        let meta_decision = matches!(&dec.gap.alternatives, Alternatives::From(s) if s.from == AlternativesFrom::ParentCues);
        for (i, c) in dec.gap.cues.iter().enumerate() {
            let at = gap.key("cues").index(i).key("id");
            let problem = match (meta_decision, c.meta.is_some()) {
                (true, false) => Some((
                    format!(
                        "cue `{}` of meta-decision `{}` is not a meta cue",
                        c.id, dec.id
                    ),
                    "the alternatives are the caller's cues, which only meta cues can assess",
                    "give it `meta = \"validity\"`, or drop it",
                )),
                (false, true) => Some((
                    format!(
                        "meta cue `{}` reads the caller's cues, but `{}` is not a meta-decision",
                        c.id, dec.id
                    ),
                    "the alternatives are not cues",
                    "meta cues belong to decisions with `alternatives = { from = \"parent_cues\" }`; drop `meta` here",
                )),
                _ => None,
            };
            if let Some((message, label, help)) = problem {
                let diag = Diagnostic::error(Code::NotMeta, message)
                    .at(file, self.value_span(file, &at), label)
                    .help(help);
                self.push(diag);
            }
        }
        let cues: Vec<&str> = dec.gap.cues.iter().map(|c| c.id.as_str()).collect();
        for (i, q) in dec.gap.requirements.quality.iter().enumerate() {
            if !cues.contains(&q.cue.as_str()) {
                let path = gap.key("requirements").key("quality").index(i).key("cue");
                let diag = Diagnostic::error(
                    Code::UnknownCue,
                    format!(
                        "requirement names cue `{}`, which the gap does not declare",
                        q.cue
                    ),
                )
                .at(file, self.value_span(file, &path), "not a cue of this gap")
                .help(unknown_name_help("cue", &q.cue, cues.iter().copied()));
                self.push(diag);
            }
        }
        // A size no choice of the named alternatives can have: `eq` or `geq` more than there
        // are (a host's alternatives are counted only at run time).
        if let (Alternatives::List(list), Some(size)) =
            (&dec.gap.alternatives, dec.gap.requirements.size)
        {
            let needs_more = matches!(size.rel, SizeRelation::Eq | SizeRelation::Geq)
                && size.n as usize > list.len();
            if needs_more {
                let path = gap.key("requirements").key("size");
                let diag = Diagnostic::error(
                    Code::SizeOverAlternatives,
                    format!(
                        "`{}` requires choices of {} alternatives, but the gap names only {}",
                        dec.id,
                        describe_size(size),
                        list.len()
                    ),
                )
                .at(file, self.value_span(file, &path), "no choice can have this size")
                .also(
                    file,
                    self.value_span(file, &gap.key("alternatives")),
                    format!("{} alternatives", list.len()),
                )
                .help(format!(
                    "require at most {} (`size = {{ rel = \"leq\", n = {} }}`), or name more alternatives",
                    list.len(),
                    list.len()
                ));
                self.push(diag);
            }
        }

        let heuristic = Path::root().key("heuristic");
        for (slot, choice) in dec.heuristic.slots() {
            self.check_choice(
                ws,
                file,
                &heuristic.key(slot.as_str()),
                choice,
                Some(slot),
                names,
            );
        }
        for (i, choice) in dec.heuristic.prefer.iter().enumerate() {
            self.check_choice(
                ws,
                file,
                &heuristic.key("prefer").index(i),
                choice,
                None,
                names,
            );
        }
        !self.errors_since(before)
    }

    /// Checks a slot choice, or a preference when `slot` is `None`.
    pub(super) fn check_choice(
        &mut self,
        ws: &Workspace,
        file: FileId,
        path: &Path,
        choice: &SlotChoice,
        slot: Option<Slot>,
        names: &[String],
    ) {
        let (name, name_path, pinned) = match choice {
            SlotChoice::Name(n) => (n.as_str(), path.clone(), None),
            SlotChoice::Pinned(p) => (p.component.as_str(), path.key("component"), Some(p)),
        };
        if name == HOLE {
            if slot.is_none() || pinned.is_some() {
                let diag = Diagnostic::error(
                    Code::MisplacedHole,
                    "`\"?\"` cannot stand for a component here",
                )
                .at(
                    file,
                    self.value_span(file, &name_path),
                    "a component id is needed",
                )
                .help(if slot.is_none() {
                    "a preference names the component it prefers; drop it to prefer nothing"
                } else {
                    "write `slot = \"?\"` to leave the whole slot open"
                });
                self.push(diag);
            }
            return;
        }
        let component = match slot {
            Some(slot) => self.check_component_in_slot(ws, file, &name_path, name, slot),
            None => match ws.component(name) {
                Some(c) => Some(&c.item),
                None => {
                    let diag = Diagnostic::error(
                        Code::UnknownComponent,
                        format!("unknown component `{name}`"),
                    )
                    .at(
                        file,
                        self.value_span(file, &name_path),
                        "not in the library",
                    )
                    .help(unknown_name_help(
                        "component",
                        name,
                        ws.components.iter().map(|c| c.item.id.as_str()),
                    ));
                    self.push(diag);
                    None
                }
            },
        };
        let Some(component) = component else {
            return;
        };
        let params: BTreeMap<String, ParamValue> =
            pinned.map(|p| p.params.clone()).unwrap_or_default();
        for (key, value) in &params {
            let Some(param) = component.params.iter().find(|p| &p.name == key) else {
                let diag = Diagnostic::error(
                    Code::UnknownParameter,
                    format!("component `{}` has no parameter `{key}`", component.id),
                )
                .at(
                    file,
                    self.key_span(file, &path.key(key)),
                    "unknown parameter",
                )
                .help(unknown_name_help(
                    &format!("parameter of `{}`", component.id),
                    key,
                    component.params.iter().map(|p| p.name.as_str()),
                ));
                self.push(diag);
                continue;
            };
            if matches!(value, ParamValue::Symbol(s) if s == HOLE) {
                continue;
            }
            if let Some(Binding::SizeRequirement) = param.bind {
                let diag = Diagnostic::error(
                    Code::BoundParameter,
                    format!(
                        "`{}.{key}` is taken from the gap's size requirement and cannot be set here",
                        component.id
                    ),
                )
                .at(
                    file,
                    self.key_span(file, &path.key(key)),
                    "bound to the size requirement",
                )
                .help(format!(
                    "drop `{key}` here and state the size in the gap instead: `[gap.requirements] size = {{ rel = \"eq\", n = {value} }}` (or `leq`, `geq`)"
                ));
                self.push(diag);
                continue;
            }
            if !in_domain(&param.domain, value) {
                self.outside_domain(file, &path.key(key), &component.id, param, value);
            }
        }
        let decision = pinned.and_then(|p| p.decision.as_deref());
        match (&component.nested, decision) {
            (None, Some(_)) => {
                let diag = Diagnostic::error(
                    Code::NotNested,
                    format!("component `{}` runs no nested decision", component.id),
                )
                .at(
                    file,
                    self.key_span(file, &path.key("decision")),
                    "not a meta-decision component",
                )
                .help("only components with a `nested` annotation take `decision`");
                self.push(diag);
            }
            (Some(nested), decision) => {
                let (wanted, at, part) = match decision {
                    Some(d) => (d, path.key("decision"), Part::Value),
                    None => (nested.default.as_str(), name_path.clone(), Part::Value),
                };
                if !names.iter().any(|n| n == wanted) {
                    let label = if decision.is_some() {
                        "no such decision".to_owned()
                    } else {
                        format!("runs `{wanted}` by default, and no such decision is loaded")
                    };
                    let diag = Diagnostic::error(Code::UnknownDecision, format!("unknown decision `{wanted}`"))
                        .at(file, self.span(file, &at, part), label)
                        .help(if decision.is_some() {
                            unknown_name_help("decision", wanted, names.iter().map(String::as_str))
                        } else {
                            format!("load the `{wanted}` decision too, or name one with `decision = \"...\"`")
                        });
                    self.push(diag);
                }
            }
            (None, None) => {}
        }
    }
}

/// A size requirement in words: `exactly 9`, `at least 9`, `at most 9`.
fn describe_size(size: crate::manifest::SizeRequirement) -> String {
    match size.rel {
        SizeRelation::Eq => format!("exactly {}", size.n),
        SizeRelation::Geq => format!("at least {}", size.n),
        SizeRelation::Leq => format!("at most {}", size.n),
    }
}

//! Name resolution and semantic checks across all loaded manifests.
//!
//! After [`crate::load`] has turned files into typed manifests, this stage puts them together
//! into a [`Workspace`]: the component library, the decisions and the cue data. It checks what no
//! schema can: ids are unique, every name resolves (components, slots, parameters, cues,
//! alternatives, nested decisions), parameter values lie in their domains, guarantees refer to
//! real parameters, and meta-decisions do not call each other in a cycle. Every problem becomes
//! a [`Diagnostic`] with a span found by document path; checking never stops at the first one.

use std::collections::{BTreeMap, HashMap, HashSet};

use crate::diagnostic::{Code, Diagnostic, unknown_name_help};
use crate::load::Manifest;
use crate::manifest::{
    Alternatives, AlternativesFrom, Binding, Component, DataManifest, DecisionManifest, DomainItem,
    HOLE, LibraryManifest, Param, ParamValue, Ref, Relation, Slot, SlotChoice,
};
use crate::source::{FileId, Part, Path, Sources};

/// A value with the file and document path it was declared at.
#[derive(Clone, Debug)]
pub struct Located<T> {
    /// The file.
    pub file: FileId,
    /// Where in the file.
    pub path: Path,
    /// The value.
    pub item: T,
}

/// Every manifest of a run, put together. Only items that passed their own checks are kept,
/// so later stages can rely on names resolving.
#[derive(Clone, Debug, Default)]
pub struct Workspace {
    /// The library's components, in load order.
    pub components: Vec<Located<Component>>,
    /// The decisions, in load order.
    pub decisions: Vec<Located<DecisionManifest>>,
    /// The cue data, in load order.
    pub data: Vec<Located<DataManifest>>,
}

impl Workspace {
    /// The component with this id.
    pub fn component(&self, id: &str) -> Option<&Located<Component>> {
        self.components.iter().find(|c| c.item.id == id)
    }

    /// The decision with this id.
    pub fn decision(&self, id: &str) -> Option<&Located<DecisionManifest>> {
        self.decisions.iter().find(|d| d.item.id == id)
    }
}

/// What resolution starts from: the loaded manifests and the built-in fallbacks.
#[derive(Clone, Copy, Debug, Default)]
pub struct Input<'a> {
    /// The manifests that loaded.
    pub manifests: &'a [Manifest],
    /// The library used when `manifests` holds none (the built-in paper library).
    pub fallback_library: &'a [(FileId, LibraryManifest)],
    /// Built-in decisions (the paper's take-the-best), used when some component or pin runs a
    /// decision of that id and no manifest declares one.
    pub fallback_decisions: &'a [(FileId, DecisionManifest)],
    /// Decisions whose files failed their schema, by id: they are declared, but have no types.
    pub unloaded_decisions: &'a [(FileId, String)],
}

/// Resolves loaded manifests into a workspace, appending diagnostics.
pub fn resolve(input: Input<'_>, sources: &Sources, diags: &mut Vec<Diagnostic>) -> Workspace {
    let manifests = input.manifests;
    let mut ws = Workspace::default();
    let mut cx = Cx { sources, diags };

    let mut libraries: Vec<(FileId, &LibraryManifest)> = manifests
        .iter()
        .filter_map(|m| match m {
            Manifest::Library(f, l) => Some((*f, l)),
            _ => None,
        })
        .collect();
    if libraries.is_empty() {
        libraries = input
            .fallback_library
            .iter()
            .map(|(f, l)| (*f, l))
            .collect();
    }
    let mut declared: HashMap<String, (FileId, Path)> = HashMap::new();
    for (file, lib) in libraries {
        for (i, component) in lib.components.iter().enumerate() {
            let path = Path::root().key("components").index(i);
            if let Some((first_file, first)) = declared.get(&component.id) {
                cx.duplicate("component", &component.id, *first_file, first, file, &path);
                continue;
            }
            declared.insert(component.id.clone(), (file, path.clone()));
            if cx.check_component(file, &path, component) {
                ws.components.push(Located {
                    file,
                    path,
                    item: component.clone(),
                });
            }
        }
    }
    cx.check_incompatible(&ws);

    let mut decisions: Vec<Located<DecisionManifest>> = Vec::new();
    for m in manifests {
        if let Manifest::Decision(file, d) = m {
            if let Some(first) = decisions.iter().find(|x| x.item.id == d.id) {
                let path = Path::root();
                cx.duplicate(
                    "decision",
                    &d.id,
                    first.file,
                    &first.path.key("id"),
                    *file,
                    &path.key("id"),
                );
                continue;
            }
            decisions.push(Located {
                file: *file,
                path: Path::root(),
                item: (**d).clone(),
            });
        }
    }
    let unloaded: HashSet<&str> = input
        .unloaded_decisions
        .iter()
        .map(|(_, id)| id.as_str())
        .collect();
    // A built-in decision fills in for one that is run but not declared, provided it resolves
    // against the library in use (a library of one's own may lack its components).
    for (file, d) in input.fallback_decisions {
        let declared =
            unloaded.contains(d.id.as_str()) || decisions.iter().any(|x| x.item.id == d.id);
        if declared || !is_run(&ws, &decisions, &d.id) {
            continue;
        }
        let located = Located {
            file: *file,
            path: Path::root(),
            item: d.clone(),
        };
        let mut scratch = Vec::new();
        let mut quiet = Cx {
            sources,
            diags: &mut scratch,
        };
        if quiet.check_decision(&ws, &located, &[]) {
            decisions.push(located);
        }
    }
    let mut names: Vec<String> = decisions.iter().map(|d| d.item.id.clone()).collect();
    names.extend(unloaded.iter().map(|id| (*id).to_owned()));
    let mut failed = Vec::new();
    for d in decisions {
        if cx.check_decision(&ws, &d, &names) {
            ws.decisions.push(d);
        } else {
            failed.push(d);
        }
    }
    cx.check_cycles(&ws);

    for m in manifests {
        if let Manifest::Data(file, data) = m {
            if cx.check_data(&ws, &failed, &unloaded, *file, data) {
                ws.data.push(Located {
                    file: *file,
                    path: Path::root(),
                    item: data.clone(),
                });
            }
        }
    }
    ws
}

/// Whether some component runs decision `id` by default, or some heuristic names it.
fn is_run(ws: &Workspace, decisions: &[Located<DecisionManifest>], id: &str) -> bool {
    let by_default = ws
        .components
        .iter()
        .any(|c| c.item.nested.as_ref().is_some_and(|n| n.default == id));
    let named = decisions.iter().any(|d| {
        d.item
            .heuristic
            .slots()
            .iter()
            .map(|(_, c)| *c)
            .chain(&d.item.heuristic.prefer)
            .any(|c| matches!(c, SlotChoice::Pinned(p) if p.decision.as_deref() == Some(id)))
    });
    by_default || named
}

/// Whether `value` lies in the domain.
pub fn in_domain(domain: &[DomainItem], value: &ParamValue) -> bool {
    domain.iter().any(|item| match (item, value) {
        (DomainItem::Bool(a), ParamValue::Bool(b)) => a == b,
        (DomainItem::Symbol(a), ParamValue::Symbol(b)) => a == b,
        (DomainItem::Range(r), ParamValue::Int(n)) => {
            r.min.is_none_or(|m| *n >= m) && r.max.is_none_or(|m| *n <= m)
        }
        _ => false,
    })
}

/// The largest integer range a domain may have and still be enumerated by default.
const MAX_ENUMERATED_RANGE: i64 = 1024;

/// Every value of a finite domain, in order; `None` when the domain is infinite or too large.
pub fn domain_values(domain: &[DomainItem]) -> Option<Vec<ParamValue>> {
    let mut values = Vec::new();
    for item in domain {
        match item {
            DomainItem::Bool(b) => values.push(ParamValue::Bool(*b)),
            DomainItem::Symbol(s) => values.push(ParamValue::Symbol(s.clone())),
            DomainItem::Range(r) => {
                let (min, max) = (r.min?, r.max?);
                if max.checked_sub(min)? >= MAX_ENUMERATED_RANGE {
                    return None;
                }
                values.extend((min..=max).map(ParamValue::Int));
            }
        }
    }
    Some(values)
}

/// The values assembly search tries for a parameter: its enumerated set, or its whole domain.
pub fn enumerated(param: &Param) -> Option<Vec<ParamValue>> {
    match &param.enumerate {
        Some(values) => Some(values.clone()),
        None => domain_values(&param.domain),
    }
}

/// The domain in words, for help lines.
pub fn describe_domain(domain: &[DomainItem]) -> String {
    let parts: Vec<String> = domain
        .iter()
        .map(|item| match item {
            DomainItem::Bool(b) => format!("`{b}`"),
            DomainItem::Symbol(s) => format!("`\"{s}\"`"),
            DomainItem::Range(r) => match (r.min, r.max) {
                (Some(a), Some(b)) => format!("an integer from {a} to {b}"),
                (Some(a), None) => format!("an integer ≥ {a}"),
                (None, Some(b)) => format!("an integer ≤ {b}"),
                (None, None) => "any integer".to_owned(),
            },
        })
        .collect();
    parts.join(", ")
}

struct Cx<'a> {
    sources: &'a Sources,
    diags: &'a mut Vec<Diagnostic>,
}

impl Cx<'_> {
    fn span(&self, file: FileId, path: &Path, part: Part) -> std::ops::Range<usize> {
        self.sources.get(file).map_or(0..0, |f| f.span(path, part))
    }

    fn push(&mut self, diag: Diagnostic) {
        self.diags.push(diag);
    }

    fn duplicate(
        &mut self,
        what: &str,
        id: &str,
        first_file: FileId,
        first: &Path,
        file: FileId,
        path: &Path,
    ) {
        let first = if first
            .0
            .last()
            .is_some_and(|s| matches!(s, crate::source::Seg::Key(k) if k == "id"))
        {
            first.clone()
        } else {
            first.key("id")
        };
        let path = if path
            .0
            .last()
            .is_some_and(|s| matches!(s, crate::source::Seg::Key(k) if k == "id"))
        {
            path.clone()
        } else {
            path.key("id")
        };
        let diag = Diagnostic::error(
            Code::DuplicateId,
            format!("{what} `{id}` is declared twice"),
        )
        .at(
            file,
            self.span(file, &path, Part::Value),
            "declared again here",
        )
        .also(
            first_file,
            self.span(first_file, &first, Part::Value),
            format!("`{id}` first declared here"),
        )
        .help(format!("rename one of them: {what} ids must be unique"));
        self.push(diag);
    }

    /// Checks one component's own annotations; true when it is usable.
    fn check_component(&mut self, file: FileId, path: &Path, c: &Component) -> bool {
        let before = self.diags.len();
        self.check_builtin(file, path, c);
        let mut seen: HashMap<&str, usize> = HashMap::new();
        for (i, p) in c.params.iter().enumerate() {
            let ppath = path.key("params").index(i);
            if let Some(&first) = seen.get(p.name.as_str()) {
                let first = path.key("params").index(first).key("name");
                let diag = Diagnostic::error(
                    Code::DuplicateId,
                    format!("parameter `{}` of `{}` is declared twice", p.name, c.id),
                )
                .at(
                    file,
                    self.span(file, &ppath.key("name"), Part::Value),
                    "declared again here",
                )
                .also(
                    file,
                    self.span(file, &first, Part::Value),
                    "first declared here",
                )
                .help("parameter names must be unique within a component");
                self.push(diag);
                continue;
            }
            seen.insert(&p.name, i);
            self.check_param(file, &ppath, c, p);
        }
        for (i, name) in c.paper.iter().enumerate() {
            if let crate::manifest::PaperName::When(variant) = name {
                let wpath = path.key("paper").index(i).key("when");
                self.check_conditions(file, &wpath, c, &variant.when);
            }
        }
        for (i, g) in c.guarantees.iter().enumerate() {
            let gpath = path.key("guarantees").index(i);
            self.check_conditions(file, &gpath.key("when"), c, &g.when);
            if let Some(size) = &g.size {
                if let Ref::Param { param } = &size.rel {
                    self.check_ref(
                        file,
                        &gpath.key("size").key("rel").key("param"),
                        c,
                        param,
                        RefKind::Relation,
                    );
                }
                if let Ref::Param { param } = &size.n {
                    self.check_ref(
                        file,
                        &gpath.key("size").key("n").key("param"),
                        c,
                        param,
                        RefKind::Count,
                    );
                }
            }
        }
        self.diags.len() == before
    }

    /// A component with the id of a built-in runs on the engine's implementation: it must fill
    /// that implementation's slot and declare the parameters it reads.
    fn check_builtin(&mut self, file: FileId, path: &Path, c: &Component) {
        let Some(builtin) = crate::builtins::find(&c.id) else {
            return;
        };
        if builtin.slot != c.slot {
            let diag = Diagnostic::error(
                Code::BuiltinMismatch,
                format!(
                    "`{}` is a built-in component of slot `{}`, declared here for `{}`",
                    c.id, builtin.slot, c.slot
                ),
            )
            .at(
                file,
                self.span(file, &path.key("slot"), Part::Value),
                format!("the engine's `{}` fills `{}`", c.id, builtin.slot),
            )
            .help(format!(
                "write `slot = \"{}\"`, or give a component of your own another id",
                builtin.slot
            ));
            self.push(diag);
        }
        let missing: Vec<String> = builtin
            .params
            .iter()
            .filter(|name| !c.params.iter().any(|p| p.name == **name))
            .map(|name| format!("`{name}`"))
            .collect();
        if !missing.is_empty() {
            let diag = Diagnostic::error(
                Code::BuiltinMismatch,
                format!(
                    "built-in component `{}` needs the parameter{} {}",
                    c.id,
                    if missing.len() == 1 { "" } else { "s" },
                    missing.join(", ")
                ),
            )
            .at(
                file,
                self.span(file, &path.key("id"), Part::Value),
                "the engine reads them",
            )
            .help("declare them (see `heuristics/library/paper.toml`), or give a component of your own another id");
            self.push(diag);
        }
    }

    /// Reports a value outside a parameter's domain, at `path`.
    fn outside_domain(
        &mut self,
        file: FileId,
        path: &Path,
        component: &str,
        param: &Param,
        value: &ParamValue,
    ) {
        let diag = Diagnostic::error(
            Code::OutsideDomain,
            format!(
                "{value} is outside the domain of `{component}.{}`",
                param.name
            ),
        )
        .at(
            file,
            self.span(file, path, Part::Value),
            "not in the domain",
        )
        .help(format!(
            "`{}` takes {}",
            param.name,
            describe_domain(&param.domain)
        ));
        self.push(diag);
    }

    /// Checks `when` conditions: each names a parameter of `c` and a value in its domain.
    fn check_conditions(
        &mut self,
        file: FileId,
        path: &Path,
        c: &Component,
        when: &BTreeMap<String, ParamValue>,
    ) {
        for (name, value) in when {
            match c.params.iter().find(|p| &p.name == name) {
                None => {
                    let diag = Diagnostic::error(
                        Code::BadGuarantee,
                        format!("condition names unknown parameter `{name}` of `{}`", c.id),
                    )
                    .at(
                        file,
                        self.span(file, &path.key(name), Part::Key),
                        "no such parameter",
                    )
                    .help(unknown_name_help(
                        "parameter",
                        name,
                        c.params.iter().map(|p| p.name.as_str()),
                    ));
                    self.push(diag);
                }
                Some(p) if !in_domain(&p.domain, value) => {
                    self.outside_domain(file, &path.key(name), &c.id, p, value);
                }
                Some(_) => {}
            }
        }
    }

    fn check_ref(&mut self, file: FileId, path: &Path, c: &Component, name: &str, kind: RefKind) {
        let Some(p) = c.params.iter().find(|p| p.name == name) else {
            let diag = Diagnostic::error(
                Code::BadGuarantee,
                format!(
                    "guarantee refers to unknown parameter `{name}` of `{}`",
                    c.id
                ),
            )
            .at(
                file,
                self.span(file, path, Part::Value),
                "no such parameter",
            )
            .help(unknown_name_help(
                "parameter",
                name,
                c.params.iter().map(|p| p.name.as_str()),
            ));
            self.push(diag);
            return;
        };
        let fits = match kind {
            RefKind::Relation => p
                .domain
                .iter()
                .all(|d| matches!(d, DomainItem::Symbol(s) if Relation::from_name(s).is_some())),
            RefKind::Count => p
                .domain
                .iter()
                .all(|d| matches!(d, DomainItem::Range(r) if r.min.is_some_and(|m| m >= 0))),
        };
        if !fits {
            let want = match kind {
                RefKind::Relation => "relation names (`eq`, `neq`, `lt`, `leq`, `gt`, `geq`)",
                RefKind::Count => "non-negative integers",
            };
            let diag = Diagnostic::error(
                Code::BadGuarantee,
                format!(
                    "parameter `{name}` of `{}` cannot stand in this guarantee",
                    c.id
                ),
            )
            .at(
                file,
                self.span(file, path, Part::Value),
                format!("its domain must hold only {want}"),
            )
            .help(format!("`{name}` takes {}", describe_domain(&p.domain)));
            self.push(diag);
        }
    }

    fn check_param(&mut self, file: FileId, path: &Path, c: &Component, p: &Param) {
        if let Some(values) = &p.enumerate {
            for (i, v) in values.iter().enumerate() {
                if !in_domain(&p.domain, v) {
                    let diag = Diagnostic::error(
                        Code::EnumeratedOutsideDomain,
                        format!(
                            "enumerated value {v} of `{}.{}` is not in its domain",
                            c.id, p.name
                        ),
                    )
                    .at(
                        file,
                        self.span(file, &path.key("enumerate").index(i), Part::Value),
                        "not in the domain",
                    )
                    .help(format!(
                        "the domain is {}; widen it or drop the value",
                        describe_domain(&p.domain)
                    ));
                    self.push(diag);
                }
            }
        }
        if let Some(v) = &p.default {
            if !in_domain(&p.domain, v) {
                let diag = Diagnostic::error(
                    Code::OutsideDomain,
                    format!("default {v} of `{}.{}` is outside its domain", c.id, p.name),
                )
                .at(
                    file,
                    self.span(file, &path.key("default"), Part::Value),
                    "not in the domain",
                )
                .help(format!("`{}` takes {}", p.name, describe_domain(&p.domain)));
                self.push(diag);
            }
        }
        match p.bind {
            Some(Binding::SizeRequirement) => {
                let integer = p.domain.iter().all(|d| matches!(d, DomainItem::Range(_)));
                if !integer || p.default.is_none() {
                    let diag = Diagnostic::error(
                        Code::BadBinding,
                        format!("`{}.{}` is bound to the size requirement but cannot hold one", c.id, p.name),
                    )
                    .at(file, self.span(file, &path.key("bind"), Part::Value), "bound here")
                    .help("a parameter bound to `size_requirement` needs an integer domain and a default");
                    self.push(diag);
                }
            }
            None => {
                if p.enumerate.is_none() && domain_values(&p.domain).is_none() {
                    let diag = Diagnostic::error(
                        Code::InfiniteDomain,
                        format!(
                            "`{}.{}` has an infinite domain and no enumerated set",
                            c.id, p.name
                        ),
                    )
                    .at(
                        file,
                        self.span(file, &path.key("domain"), Part::Value),
                        "infinite domain",
                    )
                    .help("add `enumerate = [...]` with the values assembly search should try");
                    self.push(diag);
                }
            }
        }
    }

    fn check_incompatible(&mut self, ws: &Workspace) {
        for c in &ws.components {
            for (i, r) in c.item.incompatible.iter().enumerate() {
                let path = c.path.key("incompatible").index(i).key("component");
                self.check_component_in_slot(ws, c.file, &path, &r.component, r.slot);
            }
        }
    }

    /// Resolves a component name that must fill `slot`.
    fn check_component_in_slot<'w>(
        &mut self,
        ws: &'w Workspace,
        file: FileId,
        path: &Path,
        name: &str,
        slot: Slot,
    ) -> Option<&'w Component> {
        let span = self.span(file, path, Part::Value);
        match ws.component(name) {
            None => {
                let in_slot: Vec<&str> = ws
                    .components
                    .iter()
                    .filter(|c| c.item.slot == slot)
                    .map(|c| c.item.id.as_str())
                    .collect();
                let help = match crate::diagnostic::did_you_mean(
                    name,
                    ws.components.iter().map(|c| c.item.id.as_str()),
                ) {
                    Some(close) => format!("did you mean `{close}`?"),
                    None => unknown_name_help(&format!("{slot} component"), name, in_slot),
                };
                let diag = Diagnostic::error(
                    Code::UnknownComponent,
                    format!("unknown component `{name}`"),
                )
                .at(file, span, "not in the library")
                .help(help);
                self.push(diag);
                None
            }
            Some(c) if c.item.slot != slot => {
                let in_slot: Vec<&str> = ws
                    .components
                    .iter()
                    .filter(|c| c.item.slot == slot)
                    .map(|c| c.item.id.as_str())
                    .collect();
                let diag = Diagnostic::error(
                    Code::WrongSlot,
                    format!("component `{name}` fills `{}`, not `{slot}`", c.item.slot),
                )
                .at(
                    file,
                    span,
                    format!(
                        "{} {} component",
                        a_or_an(c.item.slot.as_str()),
                        c.item.slot
                    ),
                )
                .also(
                    c.file,
                    self.span(c.file, &c.path.key("slot"), Part::Value),
                    format!("`{name}` is declared for `{}` here", c.item.slot),
                )
                .help(unknown_name_help(&format!("{slot} component"), "", in_slot));
                self.push(diag);
                None
            }
            Some(c) => Some(&c.item),
        }
    }

    /// Checks one decision; true when it is usable.
    fn check_decision(
        &mut self,
        ws: &Workspace,
        d: &Located<DecisionManifest>,
        names: &[String],
    ) -> bool {
        let before = self.diags.len();
        let file = d.file;
        let dec = &d.item;
        let gap = Path::root().key("gap");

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
                    .at(file, self.span(file, &at, Part::Value), label)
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
                .at(
                    file,
                    self.span(file, &path, Part::Value),
                    "not a cue of this gap",
                )
                .help(unknown_name_help("cue", &q.cue, cues.iter().copied()));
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
        self.diags.len() == before
    }

    fn check_unique<'s>(
        &mut self,
        file: FileId,
        list: &Path,
        items: impl Iterator<Item = &'s str>,
        key: Option<&str>,
        what: &str,
    ) {
        let mut seen: HashMap<&str, usize> = HashMap::new();
        for (i, name) in items.enumerate() {
            let at = |n: usize| match key {
                Some(k) => list.index(n).key(k),
                None => list.index(n),
            };
            if let Some(&first) = seen.get(name) {
                let diag = Diagnostic::error(
                    Code::DuplicateId,
                    format!("{what} `{name}` is listed twice"),
                )
                .at(
                    file,
                    self.span(file, &at(i), Part::Value),
                    "listed again here",
                )
                .also(
                    file,
                    self.span(file, &at(first), Part::Value),
                    "first listed here",
                )
                .help(format!("each {what} may appear once"));
                self.push(diag);
            } else {
                seen.insert(name, i);
            }
        }
    }

    /// Checks a slot choice, or a preference when `slot` is `None`.
    fn check_choice(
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
                    self.span(file, &name_path, Part::Value),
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
                        self.span(file, &name_path, Part::Value),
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
                    self.span(file, &path.key(key), Part::Key),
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
                    self.span(file, &path.key(key), Part::Key),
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
                    self.span(file, &path.key("decision"), Part::Key),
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

    /// Finds cycles of meta-decisions: a decision whose pinned nested decision leads back to it.
    fn check_cycles(&mut self, ws: &Workspace) {
        let mut edges: BTreeMap<&str, Vec<(&str, Path)>> = BTreeMap::new();
        for d in &ws.decisions {
            let heuristic = Path::root().key("heuristic");
            for (slot, choice) in d.item.heuristic.slots() {
                let SlotChoice::Pinned(p) = choice else {
                    if let SlotChoice::Name(n) = choice {
                        if let Some(nested) = ws.component(n).and_then(|c| c.item.nested.as_ref()) {
                            edges
                                .entry(&d.item.id)
                                .or_default()
                                .push((&nested.default, heuristic.key(slot.as_str())));
                        }
                    }
                    continue;
                };
                let Some(c) = ws.component(&p.component) else {
                    continue;
                };
                let Some(nested) = &c.item.nested else {
                    continue;
                };
                let target = p.decision.as_deref().unwrap_or(&nested.default);
                let at = if p.decision.is_some() {
                    heuristic.key(slot.as_str()).key("decision")
                } else {
                    heuristic.key(slot.as_str()).key("component")
                };
                edges.entry(&d.item.id).or_default().push((target, at));
            }
        }
        let mut reported: HashSet<Vec<&str>> = HashSet::new();
        for start in edges.keys() {
            let mut stack: Vec<(&str, usize)> = vec![(start, 0)];
            let mut on_path: Vec<&str> = vec![start];
            while let Some((node, next)) = stack.pop() {
                let out = edges.get(node).map_or(&[][..], Vec::as_slice);
                if next >= out.len() {
                    on_path.pop();
                    continue;
                }
                stack.push((node, next + 1));
                let target = out[next].0;
                if target == *start {
                    let mut cycle = on_path.clone();
                    let mut key = cycle.clone();
                    key.sort_unstable();
                    if reported.insert(key) {
                        cycle.push(start);
                        self.report_cycle(ws, &cycle, &edges);
                    }
                } else if !on_path.contains(&target) && edges.contains_key(target) {
                    on_path.push(target);
                    stack.push((target, 0));
                }
            }
        }
    }

    fn report_cycle(
        &mut self,
        ws: &Workspace,
        cycle: &[&str],
        edges: &BTreeMap<&str, Vec<(&str, Path)>>,
    ) {
        let chain = cycle
            .iter()
            .map(|d| format!("`{d}`"))
            .collect::<Vec<_>>()
            .join(" → ");
        let mut diag = Diagnostic::error(
            Code::MetaCycle,
            format!("meta-decisions form a cycle: {chain}"),
        );
        for pair in cycle.windows(2) {
            let (from, to) = (pair[0], pair[1]);
            let Some(d) = ws.decision(from) else { continue };
            let Some((_, path)) = edges
                .get(from)
                .and_then(|e| e.iter().find(|(t, _)| *t == to))
            else {
                continue;
            };
            let span = self.span(d.file, path, Part::Value);
            let text = format!("`{from}` runs `{to}` here");
            diag = if diag.primary.is_none() {
                diag.at(d.file, span, text)
            } else {
                diag.also(d.file, span, text)
            };
        }
        self.push(diag.help("a meta-decision must end in a decision whose cues are fixed, such as one using `fetch`"));
    }

    /// Checks cue data against its decision; true when it is usable. Data for a decision that
    /// failed its own checks is still checked against that decision's gap; data for a decision
    /// whose file failed its schema is left alone (that file's errors say what is wrong).
    fn check_data(
        &mut self,
        ws: &Workspace,
        failed: &[Located<DecisionManifest>],
        unloaded: &HashSet<&str>,
        file: FileId,
        data: &DataManifest,
    ) -> bool {
        let before = self.diags.len();
        let (decision, usable) = match ws.decision(&data.decision) {
            Some(d) => (d, true),
            None => match failed.iter().find(|d| d.item.id == data.decision) {
                Some(d) => (d, false),
                None if unloaded.contains(data.decision.as_str()) => return false,
                None => {
                    let diag = Diagnostic::error(
                        Code::UnknownDecision,
                        format!("unknown decision `{}`", data.decision),
                    )
                    .at(
                        file,
                        self.span(file, &Path::root().key("decision"), Part::Value),
                        "no such decision",
                    )
                    .help(unknown_name_help(
                        "decision",
                        &data.decision,
                        ws.decisions
                            .iter()
                            .chain(failed)
                            .map(|d| d.item.id.as_str())
                            .chain(unloaded.iter().copied()),
                    ));
                    self.push(diag);
                    return false;
                }
            },
        };
        let gap = &decision.item.gap;
        let alternatives: Vec<&str> = match (&data.alternatives, &gap.alternatives) {
            (Some(list), _) => {
                self.check_unique(
                    file,
                    &Path::root().key("alternatives"),
                    list.iter().map(String::as_str),
                    None,
                    "alternative",
                );
                list.iter().map(String::as_str).collect()
            }
            (None, Alternatives::List(list)) => list.iter().map(String::as_str).collect(),
            (None, Alternatives::From(_)) => {
                let diag = Diagnostic::error(
                    Code::BadCueData,
                    format!(
                        "decision `{}` takes its alternatives at run time",
                        data.decision
                    ),
                )
                .at(
                    file,
                    self.span(file, &Path::root().key("decision"), Part::Value),
                    "its gap lists no alternatives",
                )
                .help("list them here with `alternatives = [...]`");
                self.push(diag);
                return false;
            }
        };
        if data.alternatives.as_ref().is_some_and(Vec::is_empty) {
            let diag = Diagnostic::error(Code::Empty, "`alternatives` must not be empty")
                .at(
                    file,
                    self.span(file, &Path::root().key("alternatives"), Part::Value),
                    "empty list",
                )
                .help("list at least one alternative, or drop the key to use the gap's");
            self.push(diag);
        }
        self.check_unique(
            file,
            &Path::root().key("cues"),
            data.cues.iter().map(|c| c.id.as_str()),
            Some("id"),
            "cue",
        );
        let gap_cues: Vec<&str> = gap.cues.iter().map(|c| c.id.as_str()).collect();
        for (i, cue) in data.cues.iter().enumerate() {
            let path = Path::root().key("cues").index(i);
            if !gap_cues.contains(&cue.id.as_str()) {
                let diag = Diagnostic::error(
                    Code::UnknownCue,
                    format!(
                        "cue `{}` is not a cue of decision `{}`",
                        cue.id, data.decision
                    ),
                )
                .at(
                    file,
                    self.span(file, &path.key("id"), Part::Value),
                    "not in the gap",
                )
                .help(unknown_name_help("cue", &cue.id, gap_cues.iter().copied()));
                self.push(diag);
                continue;
            }
            match (&cue.values, &cue.uniform) {
                (Some(values), None) => {
                    for name in values.keys() {
                        if !alternatives.contains(&name.as_str()) {
                            let diag = Diagnostic::error(
                                Code::UnknownAlternative,
                                format!(
                                    "`{name}` is not an alternative of decision `{}`",
                                    data.decision
                                ),
                            )
                            .at(
                                file,
                                self.span(file, &path.key("values").key(name), Part::Key),
                                "unknown alternative",
                            )
                            .help(unknown_name_help(
                                "alternative",
                                name,
                                alternatives.iter().copied(),
                            ));
                            self.push(diag);
                        }
                    }
                    let missing: Vec<String> = alternatives
                        .iter()
                        .filter(|a| !values.contains_key(**a))
                        .map(|a| format!("`{a}`"))
                        .collect();
                    if !missing.is_empty() {
                        let diag = Diagnostic::error(
                            Code::BadCueData,
                            format!("cue `{}` has no value for {}", cue.id, missing.join(", ")),
                        )
                        .at(
                            file,
                            self.span(file, &path.key("values"), Part::Key),
                            "incomplete",
                        )
                        .help("give a value for every alternative");
                        self.push(diag);
                    }
                }
                (None, Some(u)) => {
                    if u.min >= u.max {
                        let diag = Diagnostic::error(
                            Code::BadCueData,
                            format!("cue `{}` draws from an empty range", cue.id),
                        )
                        .at(
                            file,
                            self.span(file, &path.key("uniform"), Part::Value),
                            "`min` must be below `max`",
                        )
                        .help("swap the bounds, or give fixed `values`");
                        self.push(diag);
                    }
                }
                (Some(_), Some(_)) | (None, None) => {
                    let diag = Diagnostic::error(
                        Code::BadCueData,
                        format!("cue `{}` needs exactly one of `values` and `uniform`", cue.id),
                    )
                    .at(file, self.span(file, &path.key("id"), Part::Value), "this cue")
                    .help("write `values = { alt = 1.0, ... }` or `uniform = { min = 0.0, max = 1.0 }`");
                    self.push(diag);
                }
            }
        }
        for (ci, c) in gap.cues.iter().enumerate() {
            if c.meta.is_none() && !data.cues.iter().any(|d| d.id == c.id) {
                let diag = Diagnostic::error(
                    Code::BadCueData,
                    format!("no data for cue `{}` of decision `{}`", c.id, data.decision),
                )
                .at(
                    file,
                    self.span(file, &Path::root().key("cues"), Part::Key),
                    "cue missing here",
                )
                .also(
                    decision.file,
                    self.span(
                        decision.file,
                        &Path::root().key("gap").key("cues").index(ci).key("id"),
                        Part::Value,
                    ),
                    format!("`{}` is declared here", c.id),
                )
                .help(format!("add a `[[cues]]` entry with `id = \"{}\"`", c.id));
                self.push(diag);
            }
        }
        usable && self.diags.len() == before
    }
}

fn a_or_an(word: &str) -> &'static str {
    if word.starts_with(['a', 'e', 'i', 'o', 'u']) {
        "an"
    } else {
        "a"
    }
}

#[derive(Clone, Copy)]
enum RefKind {
    Relation,
    Count,
}

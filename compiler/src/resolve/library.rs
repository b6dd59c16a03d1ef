//! Library manifests: each component's own annotations (parameters, domains, bindings,
//! guarantees, paper names), its fit with the built-in it is named after, and the components
//! its incompatibilities name.

use super::*;

impl Cx<'_> {
    /// Checks one component's own annotations; true when it is usable.
    pub(super) fn check_component(&mut self, file: FileId, path: &Path, c: &Component) -> bool {
        self.check_visible(file, &path.key("id"), &c.id, "component id");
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
                    self.value_span(file, &ppath.key("name")),
                    "declared again here",
                )
                .also(file, self.value_span(file, &first), "first declared here")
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
        !self.errors_since(before)
    }

    /// A component with the id of a built-in runs on the engine's implementation: it must fill
    /// that implementation's slot and declare the parameters it reads.
    pub(super) fn check_builtin(&mut self, file: FileId, path: &Path, c: &Component) {
        if c.host {
            self.check_host(file, path, c);
            return;
        }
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
                self.value_span(file, &path.key("slot")),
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
                self.value_span(file, &path.key("id")),
                "the engine reads them",
            )
            .help("declare them (see `heuristics/library/paper.toml`), or give a component of your own another id");
            self.push(diag);
        }
    }

    /// A host component needs an id of its own, a slot a host can fill, and no nested
    /// decision (the engine runs those only for its own meta-decision components).
    fn check_host(&mut self, file: FileId, path: &Path, c: &Component) {
        let host_span = self.value_span(file, &path.key("host"));
        if crate::builtins::find(&c.id).is_some() {
            let diag = Diagnostic::error(
                Code::HostComponent,
                format!("`{}` is a built-in component and cannot be a host component", c.id),
            )
            .at(file, self.value_span(file, &path.key("id")), "the engine implements this id")
            .also(file, host_span.clone(), "declared as implemented by the host")
            .help("give your implementation an id of its own, or drop `host = true` to use the engine's");
            self.push(diag);
        }
        if c.slot == Slot::Assess {
            let diag = Diagnostic::error(
                Code::HostComponent,
                format!("host component `{}` fills `assess`, which hosts cannot implement", c.id),
            )
            .at(file, self.value_span(file, &path.key("slot")), "a host slot must be another")
            .help("hosts take part in ASSESS through their cues (the `Cue` trait); implement a cue instead");
            self.push(diag);
        }
        if c.nested.is_some() {
            let diag = Diagnostic::error(
                Code::HostComponent,
                format!("host component `{}` declares a nested decision", c.id),
            )
            .at(file, self.value_span(file, &path.key("nested")), "the engine runs nested decisions only for its own components")
            .help("drop `nested`; a host component can run any decision of its own inside its implementation");
            self.push(diag);
        }
    }

    /// Checks `when` conditions: each names a parameter of `c` and a value in its domain.
    pub(super) fn check_conditions(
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
                        self.key_span(file, &path.key(name)),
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

    pub(super) fn check_ref(
        &mut self,
        file: FileId,
        path: &Path,
        c: &Component,
        name: &str,
        kind: RefKind,
    ) {
        let Some(p) = c.params.iter().find(|p| p.name == name) else {
            let diag = Diagnostic::error(
                Code::BadGuarantee,
                format!(
                    "guarantee refers to unknown parameter `{name}` of `{}`",
                    c.id
                ),
            )
            .at(file, self.value_span(file, path), "no such parameter")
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
                self.value_span(file, path),
                format!("its domain must hold only {want}"),
            )
            .help(format!("`{name}` takes {}", describe_domain(&p.domain)));
            self.push(diag);
        }
    }

    pub(super) fn check_param(&mut self, file: FileId, path: &Path, c: &Component, p: &Param) {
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
                        self.value_span(file, &path.key("enumerate").index(i)),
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
                    self.value_span(file, &path.key("default")),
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
                    .at(file, self.value_span(file, &path.key("bind")), "bound here")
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
                        self.value_span(file, &path.key("domain")),
                        "infinite domain",
                    )
                    .help("add `enumerate = [...]` with the values assembly search should try");
                    self.push(diag);
                }
            }
        }
    }

    pub(super) fn check_incompatible(&mut self, ws: &Workspace) {
        for c in &ws.components {
            for (i, r) in c.item.incompatible.iter().enumerate() {
                let path = c.path.key("incompatible").index(i).key("component");
                self.check_component_in_slot(ws, c.file, &path, &r.component, r.slot);
            }
        }
    }

    /// Resolves a component name that must fill `slot`.
    pub(super) fn check_component_in_slot<'w>(
        &mut self,
        ws: &'w Workspace,
        file: FileId,
        path: &Path,
        name: &str,
        slot: Slot,
    ) -> Option<&'w Component> {
        let span = self.value_span(file, path);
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
                let loaded: Vec<String> = ws
                    .libraries
                    .iter()
                    .map(|l| format!("`{}`", l.name))
                    .collect();
                let help = if loaded.is_empty() {
                    format!("{help} (no library is loaded)")
                } else {
                    format!("{help} (libraries loaded: {})", loaded.join(", "))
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
                    self.value_span(c.file, &c.path.key("slot")),
                    format!("`{name}` is declared for `{}` here", c.item.slot),
                )
                .help(unknown_name_help(&format!("{slot} component"), "", in_slot));
                self.push(diag);
                None
            }
            Some(c) => Some(&c.item),
        }
    }
}

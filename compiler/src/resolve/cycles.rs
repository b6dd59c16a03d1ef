//! Meta-decisions that run each other in a cycle, by their pins.

use super::*;

impl Cx<'_> {
    /// Finds cycles of meta-decisions: a decision whose pinned nested decision leads back to it.
    pub(super) fn check_cycles(&mut self, ws: &Workspace) {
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

    pub(super) fn report_cycle(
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
            let span = self.value_span(d.file, path);
            let text = format!("`{from}` runs `{to}` here");
            diag = if diag.primary.is_none() {
                diag.at(d.file, span, text)
            } else {
                diag.also(d.file, span, text)
            };
        }
        self.push(diag.help("a meta-decision must end in a decision whose cues are fixed, such as one using `fetch`"));
    }
}

//! Diagnostics for people: miette's graphical report, the source underlined.

use miette::{GraphicalReportHandler, GraphicalTheme};
use satisfice_compiler::diagnostic::{Diagnostic, report};
use satisfice_compiler::source::Sources;

/// Renders diagnostics with miette's graphical handler, 100 columns wide, colourless unless
/// `colour`.
pub fn render_human(diags: &[Diagnostic], sources: &Sources, colour: bool) -> String {
    let theme = if colour {
        GraphicalTheme::unicode()
    } else {
        GraphicalTheme::unicode_nocolor()
    };
    let handler = GraphicalReportHandler::new_themed(theme)
        .with_width(100)
        .with_links(false);
    let mut out = String::new();
    for diag in diags {
        if handler
            .render_report(&mut out, &report(diag, sources))
            .is_err()
        {
            out.push_str(&format!("{}: {}\n", diag.code, diag.message));
        }
        out.push('\n');
    }
    out
}

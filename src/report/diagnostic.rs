//! Errors as the command line shows them: a case error with its span as a miette
//! diagnostic (the offending text underlined, with the rule), anything else on one line.

use crate::error::Error;

/// The text of `error` for stderr; `colour` on a terminal only. The message is not wrapped
/// (keys and flags stay whole for whoever searches the output).
pub(crate) fn error_text(error: &Error, colour: bool) -> String {
    if let Error::Case(case) = error {
        if let (Some(span), false) = (&case.span, case.source.is_empty()) {
            let label = if case.rule.chars().count() <= 60 {
                case.rule.clone()
            } else {
                "here".to_string()
            };
            let diagnostic = miette::MietteDiagnostic::new(case.to_string())
                .with_label(miette::LabeledSpan::at(span.clone(), label));
            // An override is shown as itself, not as a line of a rewritten file.
            let name = if case.from_override.is_some() {
                "command line".to_string()
            } else {
                case.file.display().to_string()
            };
            let report = miette::Report::new(diagnostic)
                .with_source_code(miette::NamedSource::new(name, case.source.clone()));
            let theme = if colour {
                miette::GraphicalTheme::unicode()
            } else {
                miette::GraphicalTheme::unicode_nocolor()
            };
            let mut text = String::new();
            let rendered = miette::GraphicalReportHandler::new_themed(theme)
                .with_wrap_lines(false)
                .render_report(&mut text, report.as_ref());
            if rendered.is_ok() {
                return text;
            }
        }
    }
    format!("error: {error}")
}

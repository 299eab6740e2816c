//! Human-readable renderings of a rule base (the CLI's `--print`, the FMU documentation,
//! the README table).

use crate::{Clause, Condition, Rule, RuleBase};
use std::fmt::Write as _;

/// A condition as text: `brake is released AND accelerator_rate is fast`.
pub fn condition_text(c: &Condition) -> String {
    cond_str(c, true)
}

/// A rule as text: `if <condition> then <output> is <term>, ...`.
pub fn rule_text(r: &Rule) -> String {
    let then: Vec<String> = r
        .then
        .0
        .iter()
        .map(|(o, t)| format!("{o} is {t}"))
        .collect();
    format!(
        "if {} then {}",
        condition_text(&r.condition),
        then.join(", ")
    )
}

fn cond_str(c: &Condition, top: bool) -> String {
    let parts: Vec<String> =
        c.0.iter()
            .map(|cl| match cl {
                Clause::Is { variable, term } => format!("{variable} is {term}"),
                Clause::All(v) => {
                    let s: Vec<String> = v.iter().map(|c| cond_str(c, false)).collect();
                    format!("({})", s.join(" AND "))
                }
                Clause::Any(v) => {
                    let s: Vec<String> = v.iter().map(|c| cond_str(c, false)).collect();
                    format!("({})", s.join(" OR "))
                }
                Clause::Not(c) => format!("NOT {}", cond_str(c, false)),
            })
            .collect();
    if parts.len() > 1 && !top {
        format!("({})", parts.join(" AND "))
    } else {
        parts.join(" AND ")
    }
}

/// The rule base as Markdown: description, operators, a variable table and a rule table.
pub fn markdown(rb: &RuleBase) -> String {
    let mut s = String::new();
    if let Some(d) = &rb.description {
        let _ = writeln!(s, "{d}\n");
    }
    let _ = writeln!(
        s,
        "implication: {:?}, aggregation: {:?}, defuzzifier: {:?}\n",
        rb.implication, rb.aggregation, rb.defuzzifier
    );
    let _ = writeln!(
        s,
        "| variable | kind | universe | terms |\n|---|---|---|---|"
    );
    for (kind, list) in [("input", &rb.inputs), ("output", &rb.outputs)] {
        for v in list {
            let terms: Vec<String> = v
                .terms
                .iter()
                .map(|t| {
                    let (k, p): (&str, Vec<f64>) = if let Some(p) = t.triangle {
                        ("tri", p.to_vec())
                    } else if let Some(p) = t.trapezoid {
                        ("trap", p.to_vec())
                    } else if let Some(p) = t.left_shoulder {
                        ("left", p.to_vec())
                    } else if let Some(p) = t.right_shoulder {
                        ("right", p.to_vec())
                    } else {
                        ("?", vec![])
                    };
                    let p: Vec<String> = p.iter().map(|x| format!("{x:.4}")).collect();
                    format!("{} {k}({})", t.name, p.join(", "))
                })
                .collect();
            let _ = writeln!(
                s,
                "| `{}` | {kind} | [{}, {}] | {} |",
                v.name,
                v.range[0],
                v.range[1],
                terms.join("; ")
            );
        }
    }
    let _ = writeln!(
        s,
        "\n| # | if | then | weight | comment |\n|---|---|---|---|---|"
    );
    for (i, r) in rb.rules.iter().enumerate() {
        let then: Vec<String> = r
            .then
            .0
            .iter()
            .map(|(o, t)| format!("{o} is {t}"))
            .collect();
        let _ = writeln!(
            s,
            "| {} | {} | {} | {} | {} |",
            i + 1,
            cond_str(&r.condition, true),
            then.join(", "),
            r.weight,
            r.comment.as_deref().unwrap_or("")
        );
    }
    s
}

//! The JSON report of `quatlab check --format json`.
//!
//! The shape is a contract: `{"files": [{"path", "title", "steps": [{"line", "relation",
//! "verdict", "message", …}]}], "summary": {"verified", "refuted", "erratum",
//! "erratum_holds", "error"}}`. Fields beyond those are additions (witnesses, hints and their
//! rewritten steps, floats, side conditions, the `laws` of a step decided by the laws of the
//! algebra, syntax errors, shows, warnings, figures, and the independent audit's
//! outcome `audit`: `confirmed`, `probed`, `not-audited` with its `audit_note`, or
//! `disagreement`, which makes the step an `error`).

use crate::check::{FileTrace, HintStep, Item, Summary};
use serde_json::{json, Value};

/// The whole report as one JSON value.
pub fn json_report(files: &[FileTrace]) -> Value {
    let summary = summary_json(&Summary::of(files));
    let files: Vec<Value> = files.iter().map(file).collect();
    json!({ "files": files, "summary": summary })
}

fn file(f: &FileTrace) -> Value {
    let steps: Vec<Value> = f
        .steps()
        .map(|s| {
            let mut v = json!({
                "line": s.line,
                "relation": s.relation,
                "verdict": s.verdict.as_str(),
                "message": s.message,
                "lhs": s.lhs,
                "rhs": s.rhs,
                "against_line": s.against_line,
                "side_conditions": s.side_conditions,
            });
            if let Some(m) = v.as_object_mut() {
                if !s.across.is_empty() {
                    m.insert("across".into(), json!(s.across));
                }
                if let Some(b) = &s.by {
                    m.insert("by".into(), json!(b));
                }
                if !s.laws.is_empty() {
                    m.insert("laws".into(), json!(s.laws));
                }
                if let Some(e) = &s.erratum {
                    m.insert("erratum".into(), json!(e));
                }
                if let Some(e) = &s.mistake {
                    m.insert("mistake".into(), json!(e));
                }
                if let Some(w) = &s.witness {
                    let point: serde_json::Map<String, Value> =
                        w.point.iter().map(|(k, v)| (k.clone(), json!(v))).collect();
                    let mut wj =
                        json!({"point": point, "lhs": w.lhs, "rhs": w.rhs, "residual": w.residual});
                    if let (Some(o), false) = (wj.as_object_mut(), w.angles.is_empty()) {
                        let angles: serde_json::Map<String, Value> = w
                            .angles
                            .iter()
                            .map(|(k, v)| (k.clone(), json!(v)))
                            .collect();
                        o.insert("angles".into(), json!(angles));
                    }
                    m.insert("witness".into(), wj);
                }
                if !s.hints.is_empty() {
                    let texts: Vec<String> = s.hints.iter().map(|h| h.text()).collect();
                    let steps: Vec<HintStep> = s.hints.iter().map(|h| h.step()).collect();
                    m.insert("hints".into(), json!(texts));
                    m.insert("hint_steps".into(), json!(steps));
                }
                if let Some(r) = &s.recovery {
                    m.insert("recovery".into(), json!(r));
                }
                if let Some(fl) = &s.float {
                    let mut fj =
                        json!({"at": fl.at.name(), "lhs": fl.lhs, "rhs": fl.rhs, "diff": fl.diff});
                    let coordinates = fl.at.coordinates();
                    if let (Some(o), false) = (fj.as_object_mut(), coordinates.is_empty()) {
                        let point: serde_json::Map<String, Value> = coordinates
                            .iter()
                            .map(|(k, v)| (k.clone(), json!(v)))
                            .collect();
                        o.insert("point".into(), json!(point));
                    }
                    m.insert("f64".into(), fj);
                }
                if let Some(d) = &s.diagnostic {
                    m.insert("diagnostic".into(), json!(d));
                }
                if let Some(a) = &s.audit {
                    m.insert("audit".into(), json!(a.name()));
                    if let crate::audit::Audit::NotAudited(why) = a {
                        m.insert("audit_note".into(), json!(why));
                    }
                }
            }
            v
        })
        .collect();
    let shows: Vec<Value> = f
        .items
        .iter()
        .filter_map(|i| match i {
            Item::Show(s) => Some(json!({"line": s.line, "expr": s.expr, "exact": s.exact, "f64": s.float.as_deref().unwrap_or(""), "f64_error": s.float_error})),
            _ => None,
        })
        .collect();
    let figures: Vec<Value> = f
        .items
        .iter()
        .filter_map(|i| match i {
            Item::Figure(g) => Some(json!({"line": g.line, "kind": g.kind, "title": g.title, "series": g.series(), "points": g.points()})),
            _ => None,
        })
        .collect();
    let mut v = json!({ "path": f.path, "title": f.title, "steps": steps });
    if let Some(m) = v.as_object_mut() {
        if let Some(s) = &f.source {
            m.insert("source".into(), json!(s));
        }
        if !shows.is_empty() {
            m.insert("shows".into(), json!(shows));
        }
        if !figures.is_empty() {
            m.insert("figures".into(), json!(figures));
        }
        if !f.syntax_errors.is_empty() {
            let errs: Vec<Value> = f
                .syntax_errors
                .iter()
                .map(|e| json!({"line": e.line, "column": e.column, "message": e.message}))
                .collect();
            m.insert("syntax_errors".into(), json!(errs));
        }
        if let Some(u) = &f.unreadable {
            m.insert("unreadable".into(), json!(u));
        }
        if !f.warnings.is_empty() {
            let ws: Vec<Value> = f
                .warnings
                .iter()
                .map(|w| json!({"line": w.line, "column": w.column, "message": w.message}))
                .collect();
            m.insert("warnings".into(), json!(ws));
        }
    }
    v
}

/// The summary object.
pub fn summary_json(s: &Summary) -> Value {
    json!({"verified": s.verified, "refuted": s.refuted, "erratum": s.erratum, "erratum_holds": s.erratum_holds, "error": s.error})
}

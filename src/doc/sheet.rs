//! The layout of an exercise sheet: the questions, then the answer key on a new page.

use super::formula::formula;
use super::{Block, Document, GroupKind, Inline, ListStyle};
use crate::exercises::{Piece, Sheet};

/// Running text with displayed formulas: paragraphs and display blocks in order.
fn pieces(ps: &[Piece]) -> Vec<Block> {
    let mut out = Vec::new();
    let mut para = Vec::new();
    for p in ps {
        match p {
            Piece::Text(t) => para.push(Inline::Text(t.clone())),
            Piece::Math(src) => para.push(Inline::Math(formula(src))),
            Piece::Display(src) => {
                if !para.is_empty() {
                    out.push(Block::Para(std::mem::take(&mut para)));
                }
                out.push(Block::Display(formula(src)));
            }
        }
    }
    if !para.is_empty() {
        out.push(Block::Para(para));
    }
    out
}

/// The parts of a question: one part as its blocks, several as a lettered list.
fn parts(items: Vec<Vec<Block>>) -> Vec<Block> {
    if items.len() > 1 {
        vec![Block::List {
            style: ListStyle::Letters,
            items,
        }]
    } else {
        items.into_iter().flatten().collect()
    }
}

/// Lays out a sheet.
pub fn sheet(s: &Sheet) -> Document {
    let subtitle = pieces(&s.preamble)
        .into_iter()
        .flat_map(|b| match b {
            Block::Para(c) => c,
            _ => Vec::new(),
        })
        .collect();
    let questions = s
        .questions
        .iter()
        .map(|q| {
            let mut item = pieces(&q.intro);
            item.extend(parts(q.parts.iter().map(|p| pieces(&p.ask)).collect()));
            item
        })
        .collect();
    let answers = s
        .questions
        .iter()
        .map(|q| {
            let mut item = parts(q.parts.iter().map(|p| pieces(&p.answer)).collect());
            item.push(Block::Note(vec![Inline::Text(format!(
                "Checked exactly: {} claims verified.",
                q.checked.len()
            ))]));
            item
        })
        .collect();
    Document {
        title: s.title.clone(),
        heading: vec![Inline::Text(s.title.clone())],
        subtitle,
        blocks: vec![
            Block::List {
                style: ListStyle::Numbered(1),
                items: questions,
            },
            Block::Group {
                kind: GroupKind::Key,
                id: None,
                blocks: vec![
                    Block::Heading {
                        level: 2,
                        content: vec![Inline::Text("Answer key".into())],
                    },
                    Block::List {
                        style: ListStyle::Numbered(1),
                        items: answers,
                    },
                ],
            },
        ],
    }
}

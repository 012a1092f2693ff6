//! The communication graph: the leader on the left, the followers on a circle, one arrow per
//! edge j → i (i receives j's information), weights printed where they are not 1.

use elsync_gains::Graph;
use plotters::prelude::*;

use super::{colour, render, Figure, TICK_FONT, TITLE_FONT};
use crate::report::error::ReportError;

const SIZE: (u32, u32) = (960, 560);
const RADIUS: f64 = 28.0;

/// A polyline or polygon in pixels.
type Pixels = Vec<(i32, i32)>;

/// Pixel positions: leader at index 0, followers after it, in graph order.
fn layout(n: usize) -> Vec<(f64, f64)> {
    let (cx, cy, r) = (600.0, 300.0, 200.0);
    let mut at = vec![(150.0, cy)];
    for k in 0..n {
        let angle = std::f64::consts::PI * (1.0 + 2.0 * k as f64 / n as f64);
        at.push((cx + r * angle.cos(), cy - r * angle.sin()));
    }
    at
}

/// (from, to, weight) in layout indices.
fn edges(graph: &Graph) -> Vec<(usize, usize, f64)> {
    let mut e: Vec<(usize, usize, f64)> = graph
        .pinning
        .iter()
        .enumerate()
        .filter(|(_, b)| **b > 0.0)
        .map(|(i, b)| (0, i + 1, *b))
        .collect();
    e.extend(graph.links.iter().map(|l| (l.from + 1, l.to + 1, l.weight)));
    e
}

fn px(p: (f64, f64)) -> (i32, i32) {
    (p.0.round() as i32, p.1.round() as i32)
}

/// The arrow from `a` to `b` between the node rims, shifted sideways by `offset` px (so that
/// the two edges of a 2-cycle do not overlap): the shaft and the head's triangle.
fn arrow(a: (f64, f64), b: (f64, f64), offset: f64) -> (Pixels, Pixels) {
    let (dx, dy) = (b.0 - a.0, b.1 - a.1);
    let len = dx.hypot(dy);
    let (ux, uy) = (dx / len, dy / len);
    let (nx, ny) = (-uy * offset, ux * offset);
    let start = (a.0 + ux * RADIUS + nx, a.1 + uy * RADIUS + ny);
    let tip = (
        b.0 - ux * (RADIUS + 2.0) + nx,
        b.1 - uy * (RADIUS + 2.0) + ny,
    );
    let base = (tip.0 - ux * 20.0, tip.1 - uy * 20.0);
    let head = vec![
        px(tip),
        px((base.0 - uy * 8.0, base.1 + ux * 8.0)),
        px((base.0 + uy * 8.0, base.1 - ux * 8.0)),
    ];
    (vec![px(start), px(base)], head)
}

/// The graph figure and its data (the graph as our JSON format).
///
/// # Errors
/// [`ReportError::Figure`].
pub fn figure(graph: &Graph, topology_json: String) -> Result<Figure, ReportError> {
    let at = layout(graph.len());
    let es = edges(graph);
    let names: Vec<String> = std::iter::once(&graph.leader)
        .chain(&graph.followers)
        .map(|id| id.0.clone())
        .collect();
    let svg = render("fig-graph", SIZE, |root| {
        root.draw(&Text::new(
            "Communication graph (arrow j → i: i receives j's information)",
            (20, 14),
            TITLE_FONT,
        ))?;
        let edge_style = ShapeStyle::from(RGBColor(60, 60, 60)).stroke_width(3);
        for &(from, to, w) in &es {
            let two_way = es.iter().any(|&(f, t, _)| f == to && t == from);
            let (shaft, head) = arrow(at[from], at[to], if two_way { 7.0 } else { 0.0 });
            let style = if from == 0 {
                colour(1).stroke_width(3)
            } else {
                edge_style
            };
            root.draw(&PathElement::new(shaft.clone(), style))?;
            root.draw(&Polygon::new(head, style.color.filled()))?;
            if w != 1.0 {
                let mid = (
                    (shaft[0].0 + shaft[1].0) / 2 + 6,
                    (shaft[0].1 + shaft[1].1) / 2 - 24,
                );
                root.draw(&Text::new(
                    format!("w = {}", super::label_number(w)),
                    mid,
                    TICK_FONT,
                ))?;
            }
        }
        for (k, (p, name)) in at.iter().zip(&names).enumerate() {
            let fill = if k == 0 { colour(1) } else { colour(0) };
            root.draw(&Circle::new(px(*p), RADIUS as i32, fill.filled()))?;
            let label = TextStyle::from(("sans-serif", 24).into_font())
                .color(&WHITE)
                .pos(plotters::style::text_anchor::Pos::new(
                    plotters::style::text_anchor::HPos::Center,
                    plotters::style::text_anchor::VPos::Center,
                ));
            root.draw(&Text::new(name.clone(), px(*p), label))?;
        }
        let leader = px(at[0]);
        root.draw(&Text::new(
            "leader",
            (leader.0 - 34, leader.1 + 40),
            TICK_FONT,
        ))?;
        let legend = [
            (colour(1), "leader (robot 0); orange arrows: b_i > 0"),
            (colour(0), "followers; grey arrows: a_ij > 0"),
        ];
        for (k, (c, text)) in legend.iter().enumerate() {
            let y = 480 + 30 * k as i32;
            root.draw(&Circle::new((36, y), 10, c.filled()))?;
            root.draw(&Text::new(*text, (56, y - 10), TICK_FONT))?;
        }
        Ok(())
    })?;
    Ok(Figure {
        id: "fig-graph",
        caption: format!(
            "The graph of the scenario: leader {} and {} followers; an edge j → i means that i \
             receives j's information (a_ij, or b_i if j is the leader).",
            graph.leader.0,
            graph.len()
        ),
        svg,
        data_file: "graph.json".into(),
        data: topology_json,
    })
}

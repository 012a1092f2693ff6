//! `elsync report --sweep DIR`: the page of a finished sweep (the output directory of
//! `elsync sweep --out DIR`), any 2-D slice as a map and every axis as a marginal plot.
//!
//! A cell is one run (a row of the sweep's table). Three verdicts per cell, all from the
//! summary of `elsync simulate --json` that the row holds:
//!
//! - *converges*: the run finished and every follower's x and z errors converged (the
//!   largest value over the last tenth at most the scenario's `output.converged_threshold`)
//!   — what Theorem 1 promises, the criterion of the report's convergence map;
//! - *converges in q*: the run finished and every follower's position error converged;
//! - *guaranteed*: the theorem's sufficient condition holds (`theorem.assessment.satisfied`).
//!
//! A run that diverged or whose integrator failed meets none. Each axis's values are its
//! levels (sorted; text values in order of appearance, a graph by its index in the axis's
//! list); an axis of a random or Latin-hypercube sample with more than [`MAX_LEVELS`]
//! distinct values is cut into [`BINS`] equal bins. An axis is drawn on a log scale when its
//! range is logarithmic in the spec, or its values are positive and span a factor of at least
//! [`LOG_SPAN`]. A map's square aggregates every cell at its two levels (all other axes): its
//! colour is the fraction of them that meet the verdict. A table ranks the numeric axes by
//! how much they move the tail error (Spearman's ρ, [`super::sensitivity`]).

use std::fmt::Write as _;
use std::path::Path;

use super::error::ReportError;
use super::figures::sweep_slice::{self, CellVerdicts, Level, Levels, MapData};
use super::figures::{self, Figure};
use super::html::{esc, figure_html, table as html_table, STYLE};
use super::sensitivity::{self, Sensitivity};
use crate::sweep::path::FieldPath;
use crate::sweep::row::Datum;
use crate::sweep::spec::{Domain, Scale};
use crate::sweep::store::Store;
use crate::sweep::table::Table;
use crate::sweep::SweepError;

/// Most distinct values an axis is drawn with one level each.
pub const MAX_LEVELS: usize = 24;
/// Bins of an axis with more distinct values.
pub const BINS: usize = 12;
/// Positive values spanning at least this factor are drawn on a log scale.
pub const LOG_SPAN: f64 = 20.0;

/// An axis of the sweep with its column.
#[derive(Debug, Clone)]
struct SweepAxis {
    path: FieldPath,
    column: usize,
    log_range: bool,
}

/// Reads the sweep in `dir` and builds its page (`index.html` and the figures' data, as
/// (file name, contents)): a map over `x` × `y` (axis fields, a JSON
/// pointer or a dotted path; default the first two axes with more than one value) for each
/// verdict, and a marginal plot per axis.
///
/// # Errors
/// [`ReportError::SweepDir`] if `dir` is not a finished sweep's output,
/// [`ReportError::NotAnAxis`] for an `x` or `y` that is not an axis of it.
pub fn page(
    dir: &Path,
    x: Option<&str>,
    y: Option<&str>,
) -> Result<Vec<(String, String)>, ReportError> {
    let (expansion, table) = Store::read(dir).map_err(|e| match e {
        SweepError::OutDir { dir, problem } => ReportError::SweepDir { dir, problem },
        other => other.into(),
    })?;
    let spec = expansion.spec();
    let axes = expansion
        .axes()
        .iter()
        .map(|a| {
            let name = format!("param.{}", a.path);
            let column = table
                .columns
                .iter()
                .position(|c| *c == name)
                .ok_or_else(|| ReportError::SweepDir {
                    dir: dir.to_path_buf(),
                    problem: format!("the table has no column `{name}`"),
                })?;
            let log_range = matches!(a.domain, Domain::Range(r) if r.scale == Scale::Log);
            Ok(SweepAxis {
                path: a.path.clone(),
                column,
                log_range,
            })
        })
        .collect::<Result<Vec<_>, ReportError>>()?;
    let levels: Vec<Levels> = axes.iter().map(|a| levels_of(&table, a)).collect();
    let columns = VerdictColumns::new(&table);
    let verdicts: Vec<CellVerdicts> = table.rows.iter().map(|r| columns.verdicts(r)).collect();
    let varied: Vec<usize> = (0..axes.len())
        .filter(|&a| levels[a].levels.len() > 1)
        .collect();
    let (xa, ya) = map_axes(&axes, &varied, x, y)?;
    let mut figs = Vec::new();
    if let (Some(xa), Some(ya)) = (xa, ya) {
        let data = MapData {
            x: &levels[xa],
            y: &levels[ya],
            cells: verdicts.clone(),
            at: (0..table.rows.len())
                .map(|r| (levels[xa].of_row[r], levels[ya].of_row[r]))
                .collect(),
        };
        for k in 0..sweep_slice::VERDICTS.len() {
            figs.push(sweep_slice::map(&data, k)?);
        }
    }
    figs.push(sweep_slice::marginals(&levels, &verdicts)?);
    let named: Vec<(String, usize)> = axes
        .iter()
        .map(|a| (a.path.to_string(), a.column))
        .collect();
    let ranking = sensitivity::ranking(&table, &named);
    files(spec, &table, &axes, &levels, &figs, &ranking)
}

/// The map's axes: `--x` and `--y` where given (two different axes), else the first varied
/// axes that are not the other one; x falls back to the first axis that is not y, and without
/// a second axis there is no map.
fn map_axes(
    axes: &[SweepAxis],
    varied: &[usize],
    x: Option<&str>,
    y: Option<&str>,
) -> Result<(Option<usize>, Option<usize>), ReportError> {
    let given = |flag, field: Option<&str>| field.map(|f| find_axis(axes, flag, f)).transpose();
    let (gx, gy) = (given("--x", x)?, given("--y", y)?);
    if let (Some(a), Some(b)) = (gx, gy) {
        if a == b {
            return Err(ReportError::SameAxis {
                field: axes[a].path.to_string(),
            });
        }
    }
    let other = |taken: Option<usize>| varied.iter().copied().find(|&a| Some(a) != taken);
    let xa = gx
        .or_else(|| other(gy))
        .or_else(|| (0..axes.len()).find(|&a| Some(a) != gy));
    Ok((xa, gy.or_else(|| other(xa))))
}

fn find_axis(axes: &[SweepAxis], flag: &'static str, field: &str) -> Result<usize, ReportError> {
    let wanted = FieldPath::parse(field).ok();
    axes.iter()
        .position(|a| Some(&a.path) == wanted.as_ref())
        .ok_or_else(|| ReportError::NotAnAxis {
            flag,
            field: field.to_string(),
            axes: axes
                .iter()
                .map(|a| a.path.to_string())
                .collect::<Vec<_>>()
                .join(", "),
        })
}

/// Where a row's verdicts are: the columns of the status, the theorem's verdict and bound,
/// and every follower's `converged` flags of x and z, and of the position.
struct VerdictColumns {
    status: Option<usize>,
    satisfied: Option<usize>,
    bound: Option<usize>,
    x_z: Vec<usize>,
    position: Vec<usize>,
}

impl VerdictColumns {
    fn new(table: &Table) -> Self {
        let find = |name: &str| table.columns.iter().position(|c| c == name);
        let flags = |names: &[&str]| -> Vec<usize> {
            (0..table.columns.len())
                .filter(|&c| {
                    let col = &table.columns[c];
                    col.starts_with("agents.")
                        && names
                            .iter()
                            .any(|n| col.ends_with(&format!(".errors.{n}.converged")))
                })
                .collect()
        };
        Self {
            status: find("status"),
            satisfied: find("theorem.assessment.satisfied"),
            bound: find("theorem.assessment.kc2_bound"),
            x_z: flags(&["x", "z"]),
            position: flags(&["position"]),
        }
    }

    fn verdicts(&self, row: &[Datum]) -> CellVerdicts {
        let at = |c: Option<usize>| c.map(|c| &row[c]);
        let finished = at(self.status) == Some(&Datum::Text("ok".into()));
        // Every flag true, and there is one (a finished run has them all).
        let all =
            |cols: &[usize]| !cols.is_empty() && cols.iter().all(|&c| row[c] == Datum::Bool(true));
        let kc2_bound = match at(self.bound) {
            Some(Datum::Float(b)) if finished => Some(*b),
            _ => None,
        };
        CellVerdicts {
            met: [
                finished && all(&self.x_z),
                finished && all(&self.position),
                finished && at(self.satisfied) == Some(&Datum::Bool(true)),
            ],
            kc2_bound,
        }
    }
}

/// The levels of an axis and each row's level.
fn levels_of(table: &Table, axis: &SweepAxis) -> Levels {
    let data: Vec<&Datum> = table.column(axis.column).collect();
    let numbers: Option<Vec<f64>> = data
        .iter()
        .map(|d| match d {
            Datum::Float(x) => Some(*x),
            Datum::Int(i) => Some(*i as f64),
            _ => None,
        })
        .collect();
    let name = axis.path.to_string();
    let Some(numbers) = numbers else {
        // Text (or mixed) values: one level per distinct text, in order of appearance.
        let texts: Vec<String> = data
            .iter()
            .map(|d| crate::sweep::table::csv_text(d))
            .collect();
        let mut distinct: Vec<String> = Vec::new();
        for t in &texts {
            if !distinct.contains(t) {
                distinct.push(t.clone());
            }
        }
        let of_row = texts
            .iter()
            .map(|t| distinct.iter().position(|d| d == t).unwrap_or(0))
            .collect();
        return Levels::categorical(name, distinct, of_row);
    };
    let mut distinct = numbers.clone();
    distinct.sort_by(f64::total_cmp);
    distinct.dedup();
    let (lo, hi) = (distinct[0], distinct[distinct.len() - 1]);
    let log = axis.log_range || (lo > 0.0 && hi / lo >= LOG_SPAN);
    let scale = |v: f64| if log { v.log10() } else { v };
    if distinct.len() <= MAX_LEVELS {
        let centres: Vec<f64> = distinct.iter().map(|&v| scale(v)).collect();
        let of_row = numbers
            .iter()
            .map(|v| distinct.iter().position(|d| d == v).unwrap_or(0))
            .collect();
        let levels = distinct
            .iter()
            .zip(level_edges(&centres))
            .map(|(&value, edges)| Level { value, edges })
            .collect();
        return Levels::numeric(name, log, levels, of_row);
    }
    let edges = figures::sweep_map::edges((scale(lo), scale(hi)), BINS);
    let unscale = |v: f64| if log { 10f64.powf(v) } else { v };
    let of_row = numbers
        .iter()
        .map(|&v| {
            (((scale(v) - edges[0]) / (edges[BINS] - edges[0]) * BINS as f64) as usize)
                .min(BINS - 1)
        })
        .collect();
    let levels = (0..BINS)
        .map(|b| Level {
            value: unscale((edges[b] + edges[b + 1]) / 2.0),
            edges: (edges[b], edges[b + 1]),
        })
        .collect();
    Levels::numeric(name, log, levels, of_row)
}

/// Edges of the squares around sorted drawn centres: halfway to the neighbours, the ends as
/// far out as the nearest inner edge (±0.5 for a single level).
fn level_edges(centres: &[f64]) -> Vec<(f64, f64)> {
    let n = centres.len();
    if n == 1 {
        return vec![(centres[0] - 0.5, centres[0] + 0.5)];
    }
    let mid: Vec<f64> = centres.windows(2).map(|w| (w[0] + w[1]) / 2.0).collect();
    (0..n)
        .map(|i| {
            let lo = if i == 0 {
                2.0 * centres[0] - mid[0]
            } else {
                mid[i - 1]
            };
            let hi = if i + 1 == n {
                2.0 * centres[n - 1] - mid[n - 2]
            } else {
                mid[i]
            };
            (lo, hi)
        })
        .collect()
}

/// The page and its data files.
fn files(
    spec: &crate::sweep::spec::SweepSpec,
    table: &Table,
    axes: &[SweepAxis],
    levels: &[Levels],
    figs: &[Figure],
    ranking: &[Sensitivity],
) -> Result<Vec<(String, String)>, ReportError> {
    let status = table.columns.iter().position(|c| c == "status");
    let count = |s: &str| {
        let s = Datum::Text(s.into());
        table
            .rows
            .iter()
            .filter(|r| status.is_some_and(|c| r[c] == s))
            .count()
    };
    let mut o = String::new();
    let _ = write!(
        o,
        "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n\
<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n\
<title>elsync sweep report</title>\n<style>{STYLE}</style>\n</head>\n<body>\n\
<h1>elsync sweep report</h1>\n<p>Generated by <code>elsync report --sweep</code> from the output of \
<code>elsync sweep --out</code>: {} cells ({} finished, {} diverged, {} failed), sampling <code>{}</code>. \
Every figure is followed by a link to the data it was drawn from.</p>\n",
        table.rows.len(),
        count("ok"),
        count("diverged"),
        count("failed"),
        esc(&serde_json::to_string(&spec.sampling).unwrap_or_default()),
    );
    let rows: Vec<Vec<String>> = axes
        .iter()
        .zip(levels)
        .map(|(a, l)| {
            vec![
                format!("<code>{}</code>", esc(&a.path.to_string())),
                l.levels.len().to_string(),
                if l.log { "log" } else { "linear" }.into(),
                esc(&l.describe()),
            ]
        })
        .collect();
    html_table(&mut o, &["axis", "levels", "scale", "values"], &rows);
    let _ = writeln!(o, "<p>{}</p>", esc(CRITERIA));
    for f in figs {
        figure_html(&mut o, f);
    }
    sensitivity_html(&mut o, ranking);
    o.push_str("</body>\n</html>\n");
    let mut files = vec![("index.html".to_string(), o)];
    for f in figs {
        if !files.iter().any(|(n, _)| *n == f.data_file) {
            files.push((f.data_file.clone(), f.data.clone()));
        }
    }
    Ok(files)
}

/// The section ranking the axes by Spearman's ρ with the tail error.
fn sensitivity_html(o: &mut String, ranking: &[Sensitivity]) {
    let _ = writeln!(
        o,
        "<h2>Sensitivity: which parameter moves the tail error most</h2>\n<p>{}</p>",
        esc(SENSITIVITY)
    );
    let rows: Vec<Vec<String>> = ranking
        .iter()
        .enumerate()
        .map(|(k, s)| {
            vec![
                (k + 1).to_string(),
                format!("<code>{}</code>", esc(&s.axis)),
                s.rho.map_or("—".into(), |r| format!("{r:.3}")),
            ]
        })
        .collect();
    html_table(o, &["rank", "axis", "Spearman ρ"], &rows);
}

/// The sensitivity ranking in words, for the page.
pub const SENSITIVITY: &str = "Per numeric axis, Spearman's rank correlation ρ between the axis's value and the \
cell's tail error (the largest ‖q_i − q_0‖ over the last tenth of the horizon, over the followers; a cell that did \
not finish counts as the worst), ranked by |ρ|: ρ near ±1 means the tail error grows (or falls) with the parameter \
across the sweep, near 0 that it does not depend on it monotonically. Measured on these cells, not proven; it \
does not see interactions between axes. — where the axis or the tail is constant.";

/// The verdicts in words, for the page.
pub const CRITERIA: &str = "A cell is one run. It converges when it finished and, for every follower, the largest \
‖x_i − x_0‖ and ‖z_i − z_0‖ over the last tenth of the horizon are at most the scenario's converged threshold (what \
Theorem 1 promises, the criterion of the report's convergence map); it converges in q when the same holds for \
‖q_i − q_0‖; the theorem guarantees it when the run's summary says the gains satisfy the sufficient condition \
(theorem.assessment.satisfied, with the P of theorem.p_choice). A run that diverged or failed meets none. A map's \
square is every cell at its two levels, whatever the other axes: its colour is the fraction of them that meet the \
verdict. Where an axis is k_c2 the theorem's k_c2 bound (theorem.assessment.kc2_bound) is drawn at each level of the \
other axis where all its cells share one bound.";

//! The files of an exported crate (pure: [`generate`] returns them, `write` writes them):
//! the follower crate's source, this follower's constants as Rust source, the C interface,
//! its header, the README and the golden tests with the recorded samples.

use std::path::PathBuf;

use elsync_follower::{
    Block, Correction, Design, Law, Message, PositionLoop, Switching, X2Series, MAX_STATES,
};

use crate::export::spec::FollowerSpec;
use crate::sim::sampled::SampleRecord;

/// The follower crate's source files, embedded at build time (the exported crate builds it
/// from `follower/`).
const FOLLOWER_SOURCES: [(&str, &str); 16] = [
    ("lib.rs", include_str!("../../../follower/src/lib.rs")),
    (
        "controller.rs",
        include_str!("../../../follower/src/controller.rs"),
    ),
    ("design.rs", include_str!("../../../follower/src/design.rs")),
    (
        "exosystem.rs",
        include_str!("../../../follower/src/exosystem.rs"),
    ),
    (
        "feedforward.rs",
        include_str!("../../../follower/src/feedforward.rs"),
    ),
    (
        "generated.rs",
        include_str!("../../../follower/src/generated.rs"),
    ),
    ("law.rs", include_str!("../../../follower/src/law.rs")),
    ("math.rs", include_str!("../../../follower/src/math.rs")),
    (
        "message.rs",
        include_str!("../../../follower/src/message.rs"),
    ),
    ("model.rs", include_str!("../../../follower/src/model.rs")),
    (
        "observer.rs",
        include_str!("../../../follower/src/observer.rs"),
    ),
    ("rk4.rs", include_str!("../../../follower/src/rk4.rs")),
    ("step.rs", include_str!("../../../follower/src/step.rs")),
    ("vec2.rs", include_str!("../../../follower/src/vec2.rs")),
    (
        "virtual_leader.rs",
        include_str!("../../../follower/src/virtual_leader.rs"),
    ),
    ("x2.rs", include_str!("../../../follower/src/x2.rs")),
];

/// libm as the workspace's Cargo.lock pins it, so the crate builds `--offline` from the
/// local registry cache.
const LIBM_LOCK: &str = "[[package]]\nname = \"libm\"\nversion = \"0.2.16\"\nsource = \
    \"registry+https://github.com/rust-lang/crates.io-index\"\nchecksum = \
    \"b6d2cec3eae94f9f509c767b45932f1ada8350c4bdb85af2fcab4a3c14807981\"\n";

/// The words of one message in the golden data: seq, send_time, sender | layout << 32, then
/// x, ẑ, q, η (the templates golden.rs and golden.c read as many).
const MESSAGE_WORDS: usize = 9 + MAX_STATES;

/// Every file of the exported crate of `spec`, replaying `records`; `scenario` names the
/// scenario in the README.
#[must_use]
pub fn generate(
    spec: &FollowerSpec,
    records: &[SampleRecord],
    scenario: &str,
) -> Vec<(PathBuf, String)> {
    let lib = crate_name(&spec.id).replace('-', "_");
    let fill = |template: &str| fill(template, spec, records.len(), scenario, &lib);
    let mut files = vec![
        ("Cargo.toml".into(), cargo_toml(&crate_name(&spec.id))),
        ("Cargo.lock".into(), cargo_lock(&crate_name(&spec.id))),
        (
            "README.md".into(),
            fill(include_str!("templates/README.md")),
        ),
        ("src/lib.rs".into(), fill(include_str!("templates/lib.rs"))),
        (
            "src/ffi.rs".into(),
            include_str!("templates/ffi.rs").to_string(),
        ),
        (
            "src/params.rs".into(),
            fill(include_str!("templates/params.rs")),
        ),
        (
            "include/elsync_follower.h".into(),
            fill(include_str!("templates/elsync_follower.h")),
        ),
        (
            "tests/golden.rs".into(),
            fill(include_str!("templates/golden.rs")),
        ),
        (
            "tests/c_abi.rs".into(),
            include_str!("templates/c_abi.rs").to_string(),
        ),
        (
            "tests/golden.c".into(),
            include_str!("templates/golden.c").to_string(),
        ),
        (
            "tests/data/golden_data.rs".into(),
            golden_rust(spec, records),
        ),
        ("tests/data/golden_data.h".into(), golden_c(spec, records)),
        ("follower/Cargo.toml".into(), FOLLOWER_TOML.to_string()),
    ];
    for (name, source) in FOLLOWER_SOURCES {
        files.push((PathBuf::from("follower/src").join(name), source.to_string()));
    }
    files
}

/// The exported package's name: `elsync-follower-` and the id, every character other than
/// an ASCII letter or digit replaced by `_`.
#[must_use]
pub fn crate_name(id: &str) -> String {
    let id: String = id
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() {
                c.to_ascii_lowercase()
            } else {
                '_'
            }
        })
        .collect();
    format!("elsync-follower-{id}")
}

const FOLLOWER_TOML: &str = "[package]\nname = \"elsync-follower\"\nversion = \"0.1.0\"\n\
    edition = \"2021\"\nlicense = \"MIT\"\npublish = false\n\n[features]\ndefault = [\"std\"]\n\
    std = []\n\n[dependencies]\nlibm = \"0.2.16\"\n";

fn cargo_toml(name: &str) -> String {
    format!(
        "[package]\nname = \"{name}\"\nversion = \"0.1.0\"\nedition = \"2021\"\npublish = false\n\n\
         # Its own workspace: it builds in its own directory, wherever it is copied.\n\
         [workspace]\n\n[lib]\ncrate-type = [\"rlib\", \"staticlib\", \"cdylib\"]\n\n\
         [features]\ndefault = [\"std\"]\nstd = [\"elsync-follower/std\"]\n\n\
         [dependencies]\nelsync-follower = {{ path = \"follower\", default-features = false }}\n"
    )
}

fn cargo_lock(name: &str) -> String {
    format!(
        "# This file is automatically @generated by Cargo.\n# It is not intended for manual editing.\n\
         version = 4\n\n[[package]]\nname = \"{name}\"\nversion = \"0.1.0\"\ndependencies = [\n \
         \"elsync-follower\",\n]\n\n[[package]]\nname = \"elsync-follower\"\nversion = \"0.1.0\"\n\
         dependencies = [\n \"libm\",\n]\n\n{LIBM_LOCK}"
    )
}

/// `template` with its `@NAME@` placeholders filled, in one pass (a value is never read
/// as a placeholder).
fn fill(template: &str, spec: &FollowerSpec, samples: usize, scenario: &str, lib: &str) -> String {
    let values = placeholders(spec, samples, scenario, lib);
    let mut out = String::with_capacity(template.len());
    let mut rest = template;
    while let Some(open) = rest.find('@') {
        out.push_str(&rest[..open]);
        let after = &rest[open + 1..];
        let name = after.find('@').map(|close| &after[..close]);
        match name.and_then(|n| values.iter().find(|(k, _)| *k == n)) {
            Some((k, v)) => {
                out.push_str(v);
                rest = &after[k.len() + 1..];
            }
            None => {
                out.push('@');
                rest = after;
            }
        }
    }
    out.push_str(rest);
    out
}

/// Every placeholder of the templates and its text.
fn placeholders(
    spec: &FollowerSpec,
    samples: usize,
    scenario: &str,
    lib: &str,
) -> Vec<(&'static str, String)> {
    let Law {
        model,
        gains,
        switching,
        design,
    } = &spec.law;
    let (neighbours, weights): (Vec<String>, Vec<f64>) = spec
        .in_edges
        .iter()
        .map(|(j, a)| (j.to_string(), *a))
        .unzip();
    let neighbours_text = match spec.in_edges.is_empty() {
        true => "none".to_string(),
        false => spec
            .in_edges
            .iter()
            .zip(&spec.in_ids)
            .map(|((j, a), id)| format!("follower `{id}` (index {j}, a = {a:?})"))
            .collect::<Vec<_>>()
            .join(", "),
    };
    let leader_text = match spec.leader_weight > 0.0 {
        true => format!("b = {:?}, read", spec.leader_weight),
        false => "b = 0: not read, pass any message".to_string(),
    };
    vec![
        ("ID", spec.id.clone()),
        ("INDEX", spec.index.to_string()),
        ("IN_DEGREE", spec.in_degree().to_string()),
        ("NEIGHBOURS", neighbours.join(", ")),
        ("WEIGHTS", reals(&weights)),
        ("B", real(spec.leader_weight)),
        ("NEIGHBOURS_TEXT", neighbours_text),
        ("LEADER_TEXT", leader_text),
        ("PERIOD", real(spec.period)),
        ("MAX_AGE", real(spec.max_age())),
        ("SAMPLES", samples.to_string()),
        ("SCENARIO", scenario.to_string()),
        ("SWITCHING", switching_text(switching)),
        ("DESIGN", design_text(design)),
        ("LIB", lib.to_string()),
        ("XHAT", reals(&spec.initial.xhat)),
        ("ZHAT", reals(&spec.initial.zhat)),
        ("O", reals(&model.o)),
        ("G", real(model.g)),
        ("X2_EXPR", x2_source(&model.x2, "            ")),
        ("KO1", real(gains.ko1)),
        ("KO2", real(gains.ko2)),
        ("KC1", real(gains.kc1)),
        ("KC2", real(gains.kc2)),
        ("KC3", real(gains.kc3)),
        ("KAPPA", real(gains.kappa)),
        ("SWITCHING_EXPR", switching_expr(switching)),
        ("DESIGN_EXPR", design_expr(design)),
        (
            "IMPORTS",
            match design {
                Design::Paper => String::new(),
                Design::Repaired(_) => "Correction, ".into(),
                Design::Heterogeneous(_) => {
                    "Block, Correction, Exosystem, Heterogeneous, PositionLoop, ".into()
                }
            },
        ),
    ]
}

/// The Rust expression of a switching function.
fn switching_expr(s: &Switching) -> String {
    match s {
        Switching::Sign => "Switching::Sign".into(),
        Switching::Tanh(e) => format!("Switching::Tanh({})", real(*e)),
        Switching::Sat(e) => format!("Switching::Sat({})", real(*e)),
    }
}

fn switching_text(s: &Switching) -> String {
    match s {
        Switching::Sign => "sign".into(),
        Switching::Tanh(e) => format!("tanh, ε = {e:?}"),
        Switching::Sat(e) => format!("sat, ε = {e:?}"),
    }
}

fn design_text(d: &Design) -> String {
    let correction = |c: &Correction| {
        format!(
            "γ = {:?}, c = {:?}, β = {:?}",
            c.gamma, c.saturation, c.beta
        )
    };
    match d {
        Design::Paper => "the paper's".into(),
        Design::Repaired(c) => format!("repaired, {}", correction(c)),
        Design::Heterogeneous(h) => format!(
            "heterogeneous, {}, μ = {:?}, {} exosystem states, k_o3 = {:?}, {} position loop",
            correction(&h.correction),
            h.mu,
            h.exosystem.dim(),
            h.ko3,
            match h.position_loop {
                PositionLoop::Graph => "graph",
                PositionLoop::Local => "local",
            }
        ),
    }
}

/// A `Correction { … }` expression.
fn correction_source(c: &Correction, indent: &str) -> String {
    format!(
        "Correction {{\n{indent}    gamma: {},\n{indent}    saturation: {},\n{indent}    beta: {},\n{indent}}}",
        real(c.gamma),
        real(c.saturation),
        real(c.beta)
    )
}

/// An `X2Series { … }` expression, its closing brace at `indent`.
fn x2_source(x2: &X2Series, indent: &str) -> String {
    let coefficients: String = (x2.coefficients.iter())
        .map(|g| format!("{indent}        [{}],\n", reals(g)))
        .collect();
    format!(
        "X2Series {{\n{indent}    a0: {},\n{indent}    coefficients: [\n{coefficients}{indent}    ],\n\
         {indent}    groups: {},\n{indent}    reserved: 0,\n{indent}}}",
        real(x2.a0),
        x2.groups
    )
}

/// The Rust expression of a design.
fn design_expr(design: &Design) -> String {
    match design {
        Design::Paper => "Design::Paper".to_string(),
        Design::Repaired(c) => format!("Design::Repaired({})", correction_source(c, "        ")),
        Design::Heterogeneous(h) => {
            let blocks: Vec<String> = h
                .exosystem
                .blocks
                .iter()
                .map(|b| match *b {
                    Block::Chain { joint, len } => {
                        format!("Block::Chain {{ joint: {joint}, len: {len} }}")
                    }
                    Block::Oscillator { joint, omega } => {
                        format!(
                            "Block::Oscillator {{ joint: {joint}, omega: {} }}",
                            real(omega)
                        )
                    }
                })
                .collect();
            format!(
                "Design::Heterogeneous(Heterogeneous {{\n            correction: {},\n            mu: {},\n            \
                 leader: [{}],\n            exosystem: Exosystem {{\n                blocks: [\n                    {},\n                ],\n                \
                 count: {},\n            }},\n            ko3: {},\n            position_loop: PositionLoop::{:?},\n            \
                 leader_x2: {},\n        }})",
                correction_source(&h.correction, "            "),
                real(h.mu),
                reals(&h.leader),
                blocks.join(",\n                    "),
                h.exosystem.count,
                real(h.ko3),
                h.position_loop,
                x2_source(&h.leader_x2, "            ")
            )
        }
    }
}

/// A Rust expression of exactly `v` (Rust's `{:?}` is the shortest decimal that reads back
/// as the same double).
fn real(v: f64) -> String {
    match v {
        f64::INFINITY => "f64::INFINITY".into(),
        _ => format!("{v:?}"),
    }
}

fn reals(v: &[f64]) -> String {
    v.iter().map(|&x| real(x)).collect::<Vec<_>>().join(", ")
}

fn message_words(m: &Message) -> [u64; MESSAGE_WORDS] {
    let v = m.values();
    let header = [
        m.seq,
        m.send_time.to_bits(),
        u64::from(m.sender) | (u64::from(m.layout) << 32),
    ];
    std::array::from_fn(|k| match k {
        0..3 => header[k],
        _ => v[k - 3].to_bits(),
    })
}

/// One record's words: t, q, the inbox's messages in the order of the in-edges, the leader's,
/// the torque and the message.
fn record_words(spec: &FollowerSpec, r: &SampleRecord) -> Vec<u64> {
    let i = spec.index as usize;
    let mut w = vec![
        r.t.to_bits(),
        r.measured[i][0].to_bits(),
        r.measured[i][1].to_bits(),
    ];
    for (j, _) in &spec.in_edges {
        w.extend(message_words(&r.messages[*j as usize]));
    }
    w.extend(message_words(&r.leader));
    w.extend(r.taus[i].map(f64::to_bits));
    w.extend(message_words(&r.messages[i]));
    w
}

/// The record length in words.
fn record_len(spec: &FollowerSpec) -> usize {
    3 + MESSAGE_WORDS * (spec.in_degree() + 2) + 2
}

fn words_text(spec: &FollowerSpec, records: &[SampleRecord], suffix: &str) -> String {
    records
        .iter()
        .map(|r| {
            let line: Vec<String> = record_words(spec, r)
                .iter()
                .map(|w| format!("0x{w:016x}{suffix}"))
                .collect();
            format!("    {},\n", line.join(", "))
        })
        .collect()
}

const GOLDEN_DOC: &str =
    "The simulator's first samples of this follower, written by `elsync export`: per sample \
    t_k, q, the inbox's messages, the leader's, the torque and the message it gave, as the bits of \
    each number (a message is 25 words: seq, send_time, sender | layout << 32, x, zhat, q, eta).";

fn golden_rust(spec: &FollowerSpec, records: &[SampleRecord]) -> String {
    format!(
        "// {GOLDEN_DOC}\n\nconst GOLDEN_SAMPLES: usize = {n};\nconst GOLDEN_RECORD_WORDS: usize = {w};\n\
         #[rustfmt::skip]\nconst GOLDEN: [u64; {total}] = [\n{body}];\n",
        n = records.len(),
        w = record_len(spec),
        total = records.len() * record_len(spec),
        body = words_text(spec, records, ""),
    )
}

fn golden_c(spec: &FollowerSpec, records: &[SampleRecord]) -> String {
    format!(
        "/* {GOLDEN_DOC} */\n#include <stdint.h>\n#define GOLDEN_SAMPLES {n}\n#define GOLDEN_RECORD_WORDS {w}\n\
         static const uint64_t GOLDEN[] = {{\n{body}}};\n",
        n = records.len(),
        w = record_len(spec),
        body = words_text(spec, records, "u"),
    )
}

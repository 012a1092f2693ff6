//! TEMPORARY until the gains crate's graph type is merged.
use crate::network::Network;
pub fn network_from_graph(v: &serde_json::Value) -> Result<(Vec<String>, Network), String> {
    let s = |v: &serde_json::Value| v.as_str().map(str::to_string).or_else(|| v.as_i64().map(|i| i.to_string())).ok_or("bad id".to_string());
    let leader = s(&v["leader"])?;
    let ids: Vec<String> = v["followers"].as_array().ok_or("no followers")?.iter().map(s).collect::<Result<_,_>>()?;
    let n = ids.len();
    let mut inn = vec![vec![]; n];
    let mut b = vec![0.0; n];
    for e in v["edges"].as_array().ok_or("no edges")? {
        let from = s(&e["from"])?; let to = s(&e["to"])?;
        let w = e.get("weight").and_then(|w| w.as_f64()).unwrap_or(1.0);
        let i = ids.iter().position(|x| *x == to).ok_or("unknown to")?;
        if from == leader { b[i] += w; } else { let j = ids.iter().position(|x| *x == from).ok_or("unknown from")?; inn[i].push((j, w)); }
    }
    Ok((ids, Network::new(&inn, b)))
}

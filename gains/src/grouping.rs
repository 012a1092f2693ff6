//! Stable grouping by a small integer key (counting sort), the one construction behind the
//! compressed (CSR/CSC) layouts of the crate.

/// Items 0..keys.len() grouped by `keys[e] < n`, stable: group g is
/// `order[start[g]..start[g + 1]]`, in increasing item index. O(n + keys.len()).
pub(crate) struct Groups {
    /// Group boundaries, n + 1 entries.
    pub start: Vec<usize>,
    /// Item indices, group by group.
    pub order: Vec<usize>,
}

/// Groups the items `0..keys.len()` by their keys (each < `n`).
pub(crate) fn group_by_key(n: usize, keys: &[usize]) -> Groups {
    let mut start = vec![0usize; n + 1];
    for &k in keys {
        start[k + 1] += 1;
    }
    for g in 0..n {
        start[g + 1] += start[g];
    }
    let mut next = start[..n].to_vec();
    let mut order = vec![0usize; keys.len()];
    for (e, &k) in keys.iter().enumerate() {
        order[next[k]] = e;
        next[k] += 1;
    }
    Groups { start, order }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn groups_are_stable_and_complete() {
        let g = group_by_key(3, &[2, 0, 2, 1, 0]);
        assert_eq!(g.start, vec![0, 2, 3, 5]);
        assert_eq!(g.order, vec![1, 4, 3, 0, 2]);
        let empty = group_by_key(2, &[]);
        assert_eq!((empty.start, empty.order), (vec![0, 0, 0], vec![]));
    }
}

//! Close-match suggestions for unknown names.

use alloc::string::String;
use alloc::vec::Vec;

/// Up to three names closest to `wanted` (edit distance, or containing it).
pub(crate) fn close_matches<'a>(wanted: &str, names: impl Iterator<Item = &'a str>) -> Vec<String> {
    let limit = core::cmp::max(2, wanted.chars().count() / 3);
    let mut scored: Vec<(usize, &str)> = names
        .filter_map(|n| {
            let d = levenshtein(wanted, n);
            let contains = !wanted.is_empty() && (n.contains(wanted) || wanted.contains(n));
            (d <= limit || contains).then_some((d, n))
        })
        .collect();
    scored.sort();
    scored.into_iter().take(3).map(|(_, n)| n.into()).collect()
}

fn levenshtein(a: &str, b: &str) -> usize {
    let b: Vec<char> = b.chars().collect();
    let mut row: Vec<usize> = (0..=b.len()).collect();
    for (i, ca) in a.chars().enumerate() {
        let mut prev = row[0];
        row[0] = i + 1;
        for (j, cb) in b.iter().enumerate() {
            let cur = row[j + 1];
            row[j + 1] = if ca == *cb {
                prev
            } else {
                1 + prev.min(cur).min(row[j])
            };
            prev = cur;
        }
    }
    row[b.len()]
}

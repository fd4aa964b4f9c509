//! Close-match suggestions for unknown names (no allocation).

use crate::error::CloseNames;
use crate::model::name::Name;
use crate::storage::List;

/// Names longer than this get no edit-distance suggestion (only the substring test).
const MAX_COMPARED: usize = 64;

/// Up to three names closest to `wanted` (edit distance, or containing it), closest first.
pub(crate) fn close_matches<'a>(wanted: &str, names: impl Iterator<Item = &'a Name>) -> CloseNames {
    let limit = core::cmp::max(2, wanted.chars().count() / 3);
    let mut best: [(usize, Option<&Name>); 3] = [(usize::MAX, None); 3];
    for n in names {
        let d = levenshtein(wanted, n.as_str());
        let contains = !wanted.is_empty() && (n.contains(wanted) || wanted.contains(n.as_str()));
        if !(d <= limit || contains) {
            continue;
        }
        // insert (d, name) into the sorted top three (ties: by name, as before)
        let key = (d, n.as_str());
        if let Some(pos) = best
            .iter()
            .position(|(bd, bn)| bn.map_or(true, |b| key < (*bd, b.as_str())))
        {
            for k in (pos + 1..3).rev() {
                best[k] = best[k - 1];
            }
            best[pos] = (d, Some(n));
        }
    }
    let mut out = CloseNames::empty();
    for n in best.iter().filter_map(|(_, n)| *n) {
        let _ = out.try_push(n.clone());
    }
    out
}

fn levenshtein(a: &str, b: &str) -> usize {
    let mut bchars = ['\0'; MAX_COMPARED];
    let mut m = 0;
    for c in b.chars() {
        if m == MAX_COMPARED {
            return usize::MAX;
        }
        bchars[m] = c;
        m += 1;
    }
    let b = &bchars[..m];
    let mut row = [0usize; MAX_COMPARED + 1];
    for (j, r) in row.iter_mut().enumerate().take(m + 1) {
        *r = j;
    }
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
    row[m]
}

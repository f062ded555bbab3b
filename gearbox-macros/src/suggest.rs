//! "Did you mean …?": the closest of the words a place accepts to a misspelled one, by edit
//! distance, within rustc's bound for its own suggestions (a third of the word's length,
//! at least one edit), so a slip (`bdy`, `stifness`) gets a suggestion and an unrelated word
//! (`spring` for `shaft`) gets none.

/// The candidate closest to `word` if it is near enough to be what was meant; on a tie the
/// first listed.
pub fn closest<'c>(word: &str, candidates: &[&'c str]) -> Option<&'c str> {
    let bound = word.chars().count().max(3) / 3;
    candidates
        .iter()
        .map(|c| (distance(word, c), *c))
        .filter(|(d, c)| *d <= bound && *c != word)
        .min_by_key(|(d, _)| *d)
        .map(|(_, c)| c)
}

/// Levenshtein distance with adjacent transpositions counted as one edit (optimal string
/// alignment), so `stiffnes`, `stifness` and `stiffenss` are all one slip from `stiffness`.
fn distance(a: &str, b: &str) -> usize {
    let a: Vec<char> = a.chars().collect();
    let b: Vec<char> = b.chars().collect();
    // d[i][j]: distance between the first i chars of a and the first j of b.
    let mut d = vec![vec![0usize; b.len() + 1]; a.len() + 1];
    for (i, row) in d.iter_mut().enumerate() {
        row[0] = i;
    }
    for (j, cell) in d[0].iter_mut().enumerate() {
        *cell = j;
    }
    for i in 1..=a.len() {
        for j in 1..=b.len() {
            let cost = usize::from(a[i - 1] != b[j - 1]);
            let mut best = (d[i - 1][j] + 1)
                .min(d[i][j - 1] + 1)
                .min(d[i - 1][j - 1] + cost);
            if i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1] {
                best = best.min(d[i - 2][j - 2] + 1);
            }
            d[i][j] = best;
        }
    }
    d[a.len()][b.len()]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn distances() {
        assert_eq!(distance("bdy", "body"), 1);
        assert_eq!(distance("stifness", "stiffness"), 1);
        assert_eq!(distance("inertai", "inertia"), 1);
        assert_eq!(distance("spring", "shaft"), 5);
        assert_eq!(distance("", "abc"), 3);
    }

    #[test]
    fn suggests_only_near_words() {
        let kws = ["body", "shaft", "damper", "mesh", "param", "input"];
        assert_eq!(closest("bdy", &kws), Some("body"));
        assert_eq!(closest("mesj", &kws), Some("mesh"));
        assert_eq!(closest("spring", &kws), None);
        assert_eq!(closest("body", &kws), None);
        assert_eq!(closest("dampr", &kws), Some("damper"));
    }
}

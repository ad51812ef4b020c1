//! Figures shared by the static and the dynamic evaluation.

use crate::error::{Result, SynergiesError};

/// Leave-one-out nearest-centroid accuracy: each sample is classified by the nearest (Euclidean)
/// centroid of each class computed without it; the fraction classified as its own label. A class
/// with a single sample has no centroid when that sample is left out, so that sample counts as
/// wrong. `features` is row-major `[N, dim]`.
pub fn separation_accuracy(features: &[f64], dim: usize, labels: &[u8]) -> Result<f64> {
    if dim == 0 || features.len() != labels.len() * dim {
        return Err(SynergiesError::invalid("features", format!("{} values for {} labels of dimension {dim}", features.len(), labels.len())));
    }
    if labels.is_empty() {
        return Err(SynergiesError::invalid("labels", "no sample"));
    }
    let mut classes: Vec<u8> = labels.to_vec();
    classes.sort_unstable();
    classes.dedup();
    let mut sums = vec![0.0f64; classes.len() * dim];
    let mut counts = vec![0usize; classes.len()];
    let class_of = |l: u8| classes.binary_search(&l).unwrap();
    for (n, &l) in labels.iter().enumerate() {
        let c = class_of(l);
        counts[c] += 1;
        for d in 0..dim {
            sums[c * dim + d] += features[n * dim + d];
        }
    }
    let mut correct = 0usize;
    for (n, &l) in labels.iter().enumerate() {
        let own = class_of(l);
        let x = &features[n * dim..(n + 1) * dim];
        let mut best: Option<(f64, usize)> = None;
        for c in 0..classes.len() {
            let cnt = counts[c] - usize::from(c == own);
            if cnt == 0 {
                continue;
            }
            let mut dist = 0.0;
            for d in 0..dim {
                let s = sums[c * dim + d] - if c == own { x[d] } else { 0.0 };
                let e = x[d] - s / cnt as f64;
                dist += e * e;
            }
            if best.is_none_or(|(bd, _)| dist < bd) {
                best = Some((dist, c));
            }
        }
        if best.is_some_and(|(_, c)| c == own) {
            correct += 1;
        }
    }
    Ok(correct as f64 / labels.len() as f64)
}

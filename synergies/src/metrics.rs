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

/// Row `i` of row-major `[N, dim]` features.
fn row(features: &[f64], dim: usize, i: usize) -> &[f64] {
    &features[i * dim..(i + 1) * dim]
}

fn check_split(features: &[f64], dim: usize, labels: &[u8], train: &[usize], test: &[usize]) -> Result<Vec<u8>> {
    if dim == 0 || features.len() != labels.len() * dim {
        return Err(SynergiesError::invalid("features", format!("{} values for {} labels of dimension {dim}", features.len(), labels.len())));
    }
    if train.is_empty() || test.is_empty() {
        return Err(SynergiesError::invalid("split", format!("{} training and {} test samples; both need at least one", train.len(), test.len())));
    }
    if let Some(&i) = train.iter().chain(test).find(|&&i| i >= labels.len()) {
        return Err(SynergiesError::invalid("split", format!("index {i} is out of range 0..{}", labels.len())));
    }
    let mut classes: Vec<u8> = train.iter().map(|&i| labels[i]).collect();
    classes.sort_unstable();
    classes.dedup();
    Ok(classes)
}

/// Class means of the training samples, row-major `[classes, dim]`, and their counts.
fn class_means(features: &[f64], dim: usize, labels: &[u8], train: &[usize], classes: &[u8]) -> (Vec<f64>, Vec<usize>) {
    let mut sums = vec![0.0; classes.len() * dim];
    let mut counts = vec![0usize; classes.len()];
    for &i in train {
        let c = classes.binary_search(&labels[i]).expect("a training label");
        counts[c] += 1;
        for (d, v) in row(features, dim, i).iter().enumerate() {
            sums[c * dim + d] += v;
        }
    }
    for (c, &n) in counts.iter().enumerate() {
        sums[c * dim..(c + 1) * dim].iter_mut().for_each(|s| *s /= n as f64);
    }
    (sums, counts)
}

/// Held-out nearest-centroid accuracy: class centroids of the `train` samples, each `test` sample
/// classified by the nearest (Euclidean); the fraction classified as its own label (a test label
/// absent from training counts as wrong).
pub fn held_out_accuracy(features: &[f64], dim: usize, labels: &[u8], train: &[usize], test: &[usize]) -> Result<f64> {
    let classes = check_split(features, dim, labels, train, test)?;
    let (means, _) = class_means(features, dim, labels, train, &classes);
    let correct = test
        .iter()
        .filter(|&&i| {
            let x = row(features, dim, i);
            let dist = |c: usize| row(&means, dim, c).iter().zip(x).map(|(m, v)| (m - v) * (m - v)).sum::<f64>();
            let best = (0..classes.len()).min_by(|&a, &b| dist(a).total_cmp(&dist(b))).expect("a class");
            classes[best] == labels[i]
        })
        .count();
    Ok(correct as f64 / test.len() as f64)
}

/// Relative ridge added to LDA's pooled covariance (times its mean variance): keeps a covariance
/// of collinear features invertible without changing a well-conditioned one.
pub const LDA_RIDGE: f64 = 1e-6;

/// Held-out accuracy of linear discriminant analysis: the class means and the pooled
/// within-class covariance S of the `train` samples (plus [`LDA_RIDGE`] times its mean variance
/// on the diagonal), priors from the training counts; each `test` sample is assigned the class
/// with the largest x' S^-1 m_c - m_c' S^-1 m_c / 2 + ln p_c. The fraction assigned its own label.
pub fn lda_accuracy(features: &[f64], dim: usize, labels: &[u8], train: &[usize], test: &[usize]) -> Result<f64> {
    let classes = check_split(features, dim, labels, train, test)?;
    if train.len() <= classes.len() {
        return Err(SynergiesError::invalid("split", format!("{} training samples for {} classes; LDA's pooled covariance needs more", train.len(), classes.len())));
    }
    let (means, counts) = class_means(features, dim, labels, train, &classes);
    let mut s = nalgebra::DMatrix::<f64>::zeros(dim, dim);
    for &i in train {
        let c = classes.binary_search(&labels[i]).expect("a training label");
        let d = nalgebra::DVector::from_iterator(dim, row(features, dim, i).iter().zip(row(&means, dim, c)).map(|(v, m)| v - m));
        s += &d * d.transpose();
    }
    s /= (train.len() - classes.len()) as f64;
    let ridge = LDA_RIDGE * s.trace() / dim as f64;
    for d in 0..dim {
        s[(d, d)] += ridge.max(f64::MIN_POSITIVE);
    }
    let chol = s.cholesky().ok_or_else(|| SynergiesError::invalid("features", "the pooled covariance is not positive definite"))?;
    let weights: Vec<nalgebra::DVector<f64>> = (0..classes.len()).map(|c| chol.solve(&nalgebra::DVector::from_column_slice(row(&means, dim, c)))).collect();
    let bias: Vec<f64> = (0..classes.len())
        .map(|c| -0.5 * weights[c].dot(&nalgebra::DVector::from_column_slice(row(&means, dim, c))) + (counts[c] as f64 / train.len() as f64).ln())
        .collect();
    let correct = test
        .iter()
        .filter(|&&i| {
            let x = nalgebra::DVector::from_column_slice(row(features, dim, i));
            let score = |c: usize| weights[c].dot(&x) + bias[c];
            let best = (0..classes.len()).max_by(|&a, &b| score(a).total_cmp(&score(b))).expect("a class");
            classes[best] == labels[i]
        })
        .count();
    Ok(correct as f64 / test.len() as f64)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Two classes, each spread widely along x and narrowly along y: A round (0, 0), B round (3, 1).
    fn elongated() -> (Vec<f64>, Vec<u8>) {
        let mut f = Vec::new();
        let mut l = Vec::new();
        for (label, (mx, my)) in [(1u8, (0.0, 0.0)), (2, (3.0, 1.0))] {
            for i in 0..11 {
                let dx = i as f64 - 5.0;
                let dy = if i % 2 == 0 { 0.05 } else { -0.05 };
                f.extend([mx + dx, my + dy]);
                l.push(label);
            }
        }
        (f, l)
    }

    #[test]
    fn lda_uses_the_within_class_covariance_where_nearest_centroid_cannot() {
        let (mut f, mut l) = elongated();
        let train: Vec<usize> = (0..l.len()).collect();
        // a sample of A far along its wide axis lies nearer B's centroid
        f.extend([4.0, 0.0]);
        l.push(1);
        let test = [l.len() - 1];
        assert_eq!(held_out_accuracy(&f, 2, &l, &train, &test).unwrap(), 0.0);
        assert_eq!(lda_accuracy(&f, 2, &l, &train, &test).unwrap(), 1.0);
        // the training samples themselves are all classified right by LDA
        assert_eq!(lda_accuracy(&f, 2, &l, &train, &train).unwrap(), 1.0);
    }

    #[test]
    fn held_out_accuracy_counts_an_unseen_label_wrong_and_bad_splits_are_errors() {
        let (f, mut l) = elongated();
        l[21] = 7; // only in the test set
        let train: Vec<usize> = (0..21).collect();
        assert_eq!(held_out_accuracy(&f, 2, &l, &train, &[0, 21]).unwrap(), 0.5);
        assert!(held_out_accuracy(&f, 2, &l, &train, &[]).unwrap_err().to_string().contains("test"));
        assert!(held_out_accuracy(&f, 2, &l, &train, &[99]).unwrap_err().to_string().contains("99"));
        assert!(lda_accuracy(&f[..10], 2, &l, &train, &[0]).is_err());
        assert!(lda_accuracy(&f, 2, &l, &[0, 11], &[1]).unwrap_err().to_string().contains("LDA"));
    }
}

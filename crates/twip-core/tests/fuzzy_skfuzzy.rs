//! The Table-1 system against scikit-fuzzy 0.5.0 (tools/reference/fuzzy_skfuzzy.py, which writes
//! tests/data/fuzzy_skfuzzy.csv: a 21 x 21 grid over [-1, 1]^2 plus hand-picked points, output
//! universe sampled on 20001 points, step DY = 1e-4).

use twip_core::fuzzy::{Defuzzifier, Mamdani};

const CSV: &str = include_str!("data/fuzzy_skfuzzy.csv");
/// skfuzzy's output-universe sample step.
const DY: f64 = 2.0 / 20_000.0;

fn rows() -> Vec<[f64; 5]> {
    let mut lines = CSV.lines();
    assert_eq!(lines.next(), Some("e_n,de_n,centroid,bisector,mom"), "unexpected header");
    lines
        .map(|l| {
            let v: Vec<f64> = l.split(',').map(|s| s.parse().unwrap()).collect();
            [v[0], v[1], v[2], v[3], v[4]]
        })
        .collect()
}

#[test]
fn agrees_with_skfuzzy() {
    let f = Mamdani::<f64, 5>::table1();
    let rows = rows();
    assert!(rows.len() >= 441, "the 21 x 21 grid is missing");
    let mut worst = [0.0f64; 3];
    for [e, de, c, b, m] in rows {
        let ours = [
            f.evaluate(e, de, Defuzzifier::Centroid),
            f.evaluate(e, de, Defuzzifier::Bisector),
            f.evaluate(e, de, Defuzzifier::MeanOfMaximum),
        ];
        let diff = [(ours[0] - c).abs(), (ours[1] - b).abs(), (ours[2] - m).abs()];
        // Centroid: skfuzzy integrates the linear interpolant of the samples exactly, so it is
        // off only inside the few sample intervals that hold a kink of the aggregate, each by
        // O(DY^2) = 1e-8 of area; 1e-6 leaves room for all kinks together.
        assert!(diff[0] <= 1e-6, "centroid at ({e}, {de}): {} vs skfuzzy {c}", ours[0]);
        // Bisector: skfuzzy solves the area equation inside one sample interval of the
        // interpolant; the interpolant differs from the aggregate within one sample of a
        // kink, so the split point can move by at most one step.
        assert!(diff[1] <= DY, "bisector at ({e}, {de}): {} vs skfuzzy {b}", ours[1]);
        // Mean of maximum: skfuzzy takes np.mean(x[mfx == mfx.max()]), the mean of the SAMPLES
        // on the plateau. Its ends are not samples, so each end moves inward by less than one
        // step: the mean moves by less than DY/2 per end (less than DY overall). Both codes
        // mean the same set here (the Lebesgue mean of the plateau; at height 1 the single
        // centre, which is a sample); they would part only at a floating-point tie of two clip
        // heights, which this grid does not contain (see the script's header).
        assert!(diff[2] < DY, "mom at ({e}, {de}): {} vs skfuzzy {m}", ours[2]);
        for (w, d) in worst.iter_mut().zip(diff) {
            *w = w.max(d);
        }
    }
    println!("max |twip - skfuzzy|: centroid {:e}, bisector {:e}, mom {:e}", worst[0], worst[1], worst[2]);
}

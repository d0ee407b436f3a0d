//! Print the consequent centroid intervals of the paper's default output sets Y1..Y4.

use it2_fuzzy::{FlcConfig, It2Flc};

fn main() {
    let flc = It2Flc::new(FlcConfig::default()).expect("default configuration is valid");
    for (k, (y, c)) in flc
        .consequent_centroids()
        .iter()
        .zip(flc.config().centres)
        .enumerate()
    {
        println!(
            "Y{}: c = {c:+.17}  [yl, yr] = [{:+.17}, {:+.17}]  d = {:.17} / {:.17}",
            k + 1,
            y.lo,
            y.hi,
            c - y.lo,
            y.hi - c
        );
    }
}

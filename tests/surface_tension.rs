//! Surface-tension validations (SPEC §10) at the reduced sizes CI can afford; the full tables
//! come from `cargo run --release --example validate` (same drivers, tests/common/validation.rs).

mod common;

use common::validation;

/// Cube → sphere (Fig. 2), 12³ particles for 3 s, the same c and Δt at k = 1.0 and 1.4: the
/// refined radius reaches the roundness bound without clustering; the original does not.
#[test]
fn the_enlarged_radius_pulls_a_cube_into_a_sphere() {
    let rows = validation::cube_to_sphere(true);
    let at = |k: f32| rows.iter().find(|r| r.model == "cosine" && r.k == k).expect("row");
    let (original, refined) = (at(1.0), at(1.4));
    assert!(refined.ratio <= refined.bound, "k = 1.4: r_max/r_min {:.4} > {:.4}", refined.ratio, refined.bound);
    assert!(refined.clustered < 0.01, "k = 1.4: {:.2} % clustered", refined.clustered * 100.0);
    assert_eq!(refined.outside, 0);
    assert!(original.ratio > refined.ratio, "k = 1.0 should stay less round than k = 1.4");
}

//! Surface particle detection (Yang et al. 2016 §4.3; docs/surface.md): the cover-vector
//! detector on perfect and jittered lattices, against the colour-gradient and neighbour-count
//! baselines on spheres with and without a cavity, the body restriction and the layer peeling
//! of Fig. 6. `cargo test --release --test surface_detection -- --nocapture` prints the
//! comparison table.

use sph_core::surface::{
    CoverVectorDetector, CoverVectorParams, DetectorChoice, NOT_PEELED, SurfaceClassifier, peel_layers,
};
use sph_validate::surface_shapes::{
    DX, JITTER, block, detection_rows, detection_table, format_table, precision_recall, touching_blocks,
};

fn cover_vector(dx: f32) -> CoverVectorDetector {
    CoverVectorDetector::new(CoverVectorParams::for_support(2.0 * dx)).expect("defaults are valid")
}

fn flags(
    detector: &mut impl SurfaceClassifier,
    positions: &[sph_core::glam::Vec3],
    bodies: Option<&[u32]>,
) -> Vec<bool> {
    let mut surface = vec![false; positions.len()];
    detector.classify(positions, bodies, &mut surface);
    surface
}

/// A perfect N³ block flags exactly its outer shell, N³ − (N − 2)³ particles, at the exact
/// spacing 1/64 and at 0.01, where lattice distances carry rounding: the paper's radii keep
/// clear of every lattice distance.
#[test]
fn a_perfect_block_flags_exactly_its_outer_shell() {
    for dx in [DX, 0.01] {
        let mut detector = cover_vector(dx);
        for n in [10, 20] {
            let shape = block(n, dx, 0.0, 0);
            // The distance truth is the lattice's outer shell of index (surface_shapes doc).
            let shell: Vec<bool> =
                shape.index.iter().map(|p| p.min_element() == 0 || p.max_element() == n - 1).collect();
            assert_eq!(shape.outer, shell);
            let surface = flags(&mut detector, &shape.positions, None);
            let expected = (n.pow(3) - (n - 2).pow(3)) as usize;
            assert_eq!(surface.iter().filter(|&&s| s).count(), expected, "N = {n}, Δx = {dx}");
            assert_eq!(surface, shell, "N = {n}, Δx = {dx}: the flagged set is not the shell");
        }
    }
}

/// With ±0.1Δx jitter the cover vector misclassifies under 1 % of a block against the lattice
/// shell, for several seeds and both sizes.
#[test]
fn a_jittered_block_is_misclassified_below_one_percent() {
    let mut detector = cover_vector(DX);
    for n in [10, 20] {
        for seed in 1..=4 {
            let shape = block(n, DX, JITTER, seed);
            let shell: Vec<bool> =
                shape.index.iter().map(|p| p.min_element() == 0 || p.max_element() == n - 1).collect();
            assert_eq!(shape.outer, shell, "jitter ±{JITTER}Δx keeps the truth on the shell");
            let surface = flags(&mut detector, &shape.positions, None);
            let wrong = surface.iter().zip(&shell).filter(|(a, b)| a != b).count();
            let share = wrong as f64 / surface.len() as f64;
            let (precision, recall) = precision_recall(&shell, &surface);
            println!(
                "jittered block N = {n}, seed {seed}: {wrong} of {} misclassified, P {precision:.3} R {recall:.3}",
                surface.len()
            );
            assert!(share < 0.01, "N = {n}, seed {seed}: {:.2} % misclassified", 100.0 * share);
        }
    }
}

/// On the jittered sphere and both layers of the cavity sphere (each summed over 4 seeds) the
/// cover vector has a higher F1 score (surface_shapes::f1) than either baseline, and on the
/// perfect blocks it is exact. Prints the whole table.
#[test]
fn the_cover_vector_beats_both_baselines_on_curved_surfaces() {
    let rows = detection_rows(false);
    println!("\n{}", format_table(&rows));
    let curved: Vec<_> = rows.iter().filter(|r| !r.is_block).collect();
    assert_eq!(curved.len(), 3);
    for r in curved {
        let cover = r.score(DetectorChoice::CoverVector);
        for baseline in [DetectorChoice::ColourGradient, DetectorChoice::NeighbourCount] {
            let other = r.score(baseline);
            assert!(
                cover.f1() > other.f1(),
                "{}: cover vector F1 {:.3} does not beat {} F1 {:.3}",
                r.shape,
                cover.f1(),
                baseline.name(),
                other.f1()
            );
        }
    }
    for r in rows.iter().filter(|r| r.is_block) {
        assert_eq!(r.score(DetectorChoice::CoverVector).tally.misclassified(), 0, "{}", r.shape);
    }
}

/// The quick table (smaller spheres, 2 seeds) renders one line per shape. Its curved figures
/// are printed, not ranked: at R = 10–12Δx and R_in = 6Δx = 3h the cover vector and the colour
/// gradient differ by less than the spread between seeds, so the ranking is asserted on the
/// full table only.
#[test]
fn the_quick_table_lists_every_shape() {
    let table = detection_table(true);
    println!("\n{table}");
    let lines: Vec<&str> = table.lines().filter(|l| l.starts_with("| ")).collect();
    assert_eq!(lines.len(), 1 + 6, "a header and six shapes");
    assert!(lines[1].starts_with("| block N = 10 | 1000 | 488 | P 1.000 / R 1.000 (488/488"), "{}", lines[1]);
}

/// Two touching 10³ blocks of different bodies: without the restriction the contact faces are
/// covered by the other block (one 20 × 10 × 10 shell); with it, each block keeps its own shell.
#[test]
fn the_body_restriction_keeps_the_contact_faces_surface() {
    let (shape, bodies) = touching_blocks(10, DX);
    for choice in DetectorChoice::ALL {
        let mut detector = choice.build(DX, 2.0 * DX).expect("defaults are valid");
        let merged = flags(&mut detector, &shape.positions, None);
        let separate = flags(&mut detector, &shape.positions, Some(&bodies));
        let count = |v: &[bool]| v.iter().filter(|&&s| s).count();
        assert_eq!(count(&merged), 2000 - 18 * 8 * 8, "{}", choice.name());
        assert_eq!(separate, shape.outer, "{}: each body's own shell", choice.name());
        let contact = shape.index.iter().zip(&separate).filter(|(p, _)| p.x == 9 || p.x == 10);
        assert!(contact.clone().all(|(_, &s)| s), "{}: the contact faces are surface", choice.name());
        assert_eq!(contact.count(), 200);
    }
}

/// Peeling a perfect 10³ block (Fig. 6) gives the shells 10³ − 8³, 8³ − 6³, …, 2³, one per
/// layer, with the cover vector; a limit of 3 layers leaves the 4³ core unpeeled.
#[test]
fn peeling_a_block_gives_its_shells_one_by_one() {
    let shape = block(10, DX, 0.0, 0);
    let mut detector = cover_vector(DX);
    let layers = peel_layers(&mut detector, &shape.positions, None, 10);
    let sizes: Vec<usize> = (0..6).map(|l| layers.iter().filter(|&&x| x == l).count()).collect();
    println!("10³ block layers: {sizes:?}");
    assert_eq!(sizes, [1000 - 512, 512 - 216, 216 - 64, 64 - 8, 8, 0]);
    // Each particle's layer is its distance in index steps from the nearest face.
    for (p, &l) in shape.index.iter().zip(&layers) {
        let depth = p.min_element().min(9 - p.max_element()) as u32;
        assert_eq!(l, depth, "site {p}");
    }
    let limited = peel_layers(&mut detector, &shape.positions, None, 3);
    assert_eq!(limited.iter().filter(|&&x| x == NOT_PEELED).count(), 64);
}

//! Surface-tension validations (docs/validation.md, "Interaction forces") at the reduced sizes
//! CI can afford; the full tables come from `cargo run --release --example validate` (same
//! drivers, the sph-validate crate).

use sph_validate::{Options, contact, cube, laplace, oscillation};

/// Cube → sphere (Fig. 2), 12³ particles for 3 s, the same c and Δt at k = 1.0 and 1.4: the
/// refined radius reaches the roundness bound without clustering; the original does not.
#[test]
fn the_enlarged_radius_pulls_a_cube_into_a_sphere() {
    let rows = cube::cube_to_sphere(Options::quick());
    let at = |k: f32| rows.iter().find(|r| r.model == "cosine" && r.k == k).expect("row");
    let (original, refined) = (at(1.0), at(1.4));
    assert!(refined.ratio <= refined.bound, "k = 1.4: r_max/r_min {:.4} > {:.4}", refined.ratio, refined.bound);
    assert!(refined.clustered < 0.01, "k = 1.4: {:.2} % clustered", refined.clustered * 100.0);
    assert_eq!(refined.outside, 0);
    assert!(original.ratio > refined.ratio, "k = 1.0 should stay less round than k = 1.4");
}

/// Ask for a contact angle, get it: a drop whose scene asks `contact_angle_deg = 90`
/// (converted by the default, measured relation) is started flatter (65°) and taller (115°),
/// 3 s each under random momentum-free kicks of 1Δx per frame falling to 0 over 1.5 s; the mean
/// of the two ends within ±5° of 90° and they end less than 10° apart (without kicks the lines
/// pin 30° apart). Both runs also end nearer the vacuum relation than the paper's at the ratio
/// the scene resolved: the measurement that makes `vacuum` the analytic relation of choice
/// (the full sweep and the asked-angle table: `cargo run --release --example validate --
/// contact`, docs/validation.md).
#[test]
fn a_drop_asked_for_90_degrees_settles_at_90_degrees() {
    let row = contact_runs_for(90.0);
    let asked = row.predicted[0];
    assert!((asked - 90.0).abs() < 1e-3, "the measured relation does not round-trip: {asked}");
    assert!((row.measured - 90.0).abs() < 5.0, "asked for 90°, got {:.1}°", row.measured);
    assert!(row.hysteresis < 10.0, "the agitated starts end {:.1}° apart: the contact line pinned", row.hysteresis);
}

/// Strong adhesion, reduced: 50° resolves to c_σβ/c_ββ ≈ 0.89, where the driver vibrates with
/// its strong protocol (2Δx per frame over 5 s of 7 s, plate friction 1e-3). Neither start may
/// break up, their mean must be within ±5° of 50° (52.2°) and they must end less than 20°
/// apart (14.1°; the standard protocol left them 38° apart), both nearer the vacuum relation
/// than the paper's.
#[test]
fn a_drop_asked_for_50_degrees_settles_at_50_degrees_under_strong_vibration() {
    let row = contact_runs_for(50.0);
    assert!(row.ratio >= contact::STRONG_ADHESION_RATIO, "50° resolved to {}, below the strong protocol", row.ratio);
    assert!((row.measured - 50.0).abs() < 5.0, "asked for 50°, got {:.1}°", row.measured);
    assert!(row.hysteresis < 20.0, "the agitated starts end {:.1}° apart: the contact line pinned", row.hysteresis);
}

/// The reduced contact-angle run asking for `asked` degrees: both starts must end with an
/// angle (neither broke up nor left the plate), nearer the vacuum relation than the paper's.
fn contact_runs_for(asked: f64) -> contact::ContactRow {
    let (rows, runs) = contact::contact_angles_of(Options::quick(), Some(asked));
    let row = *rows.first().expect("one angle");
    let [asked, vacuum, paper] = row.predicted;
    println!(
        "asked {asked:.1}°: measured {:.1}° (hysteresis {:.1}°) at c_σβ/c_ββ = {:.4}, where vacuum predicts {vacuum:.1}°, paper {paper:.1}°",
        row.measured, row.hysteresis, row.ratio
    );
    assert_eq!(runs.len(), 2);
    for run in &runs {
        let angle = 0.5 * (run.cap_deg + run.sphere_deg);
        let start = if run.receding { "receding" } else { "advancing" };
        println!("  {start}: cap {:.1}°, sphere {:.1}°", run.cap_deg, run.sphere_deg);
        assert!(angle.is_finite(), "a start broke up or left the plate: {run:?}");
        assert!((angle - vacuum).abs() < (angle - paper).abs(), "{angle:.1}° is nearer the paper relation");
    }
    row
}

/// Young–Laplace, reduced: melted 8 and 10Δx drops at Δx = 0.01 m, two seeds each, the same
/// melt as the full table but 75 frames instead of 100 (the full table: five radii 8–16Δx,
/// more seeds, two resolutions, `cargo run --release --example validate -- laplace`). Each
/// radius's mechanical interior pressure P_in must give P_in·R/2 within 15 % of the γ asked for
/// (the full table's radii scatter by ±6 % about its fit; two seeds of one radius by ±4 %).
#[test]
fn droplet_pressure_follows_young_laplace_with_the_calibrated_surface_tension() {
    let fits = laplace::young_laplace(Options::quick());
    let fit = fits.first().expect("one resolution");
    println!(
        "Δx = {}: slope γ ÷ γ asked {:.3} (intercept {:.2} Pa); PCISPH p: {:.3}; per radius P·R/(2γ): {:?}",
        fit.dx, fit.ratio, fit.intercept, fit.pcisph_ratio, fit.per_radius
    );
    assert_eq!(fit.drops, 4, "every drop ran");
    for &(cells, ratio) in &fit.per_radius {
        assert!((ratio - 1.0).abs() < 0.15, "{cells}Δx drop: P_in·R/2 = {ratio:.3} × the γ asked for");
    }
}

/// The calibration follows k: `akinci2013` at k = 2.0, where the k = 1.4 ratio gave 0.63 × the
/// γ asked (docs/validation.md), melted 8 and 10Δx drops as above. Each radius's P_in·R/2 must
/// be within 15 % of the γ asked for.
#[test]
fn an_akinci2013_drop_at_k_2_keeps_the_surface_tension_asked_for() {
    let case = laplace::LaplaceCase { model: "akinci2013", k: 2.0, radii: vec![8.0, 10.0] };
    let fits = laplace::young_laplace_of(Options::quick(), Some(case));
    let fit = fits.first().expect("one resolution");
    println!("akinci2013, k = 2: slope γ ÷ γ asked {:.3}; per radius P·R/(2γ): {:?}", fit.ratio, fit.per_radius);
    assert_eq!(fit.drops, 4, "every drop ran");
    for &(cells, ratio) in &fit.per_radius {
        assert!((ratio - 1.0).abs() < 0.15, "{cells}Δx drop: P_in·R/2 = {ratio:.3} × the γ asked for");
    }
}

/// The start of [`a_small_drop_rings_at_the_capillary_frequency`] with `akinci2013` at 10Δx,
/// one seed, 5 s: its curvature term carries most of its γ and adds no elasticity, so this
/// drop rings within 10 % where the cosine one reads 1.13–1.30 (0.968 and 0.972 for seeds 0
/// and 1, docs/validation.md).
#[test]
fn an_akinci2013_drop_of_10_spacings_rings_at_the_capillary_frequency() {
    let case = oscillation::OscillationCase { model: "akinci2013", cells: 10.0, duration: 5.0, seeds: 1 };
    let ratio = oscillation::oscillation_of(Options::quick(), Some(case)).expect("an l = 2 oscillation is fitted");
    println!("akinci2013, 10Δx drop: ω / √(8γ/ρR³) = {ratio:.3}");
    assert!((ratio - 1.0).abs() < 0.1, "ω is {ratio:.3} × the capillary frequency");
}

/// l = 2 oscillation, reduced: a 6Δx drop (the smallest Young–Laplace radius), melted 1 s and
/// settled 1 s, kicked to D_z = 0.15, ν = 3e-4, rings within 10 % of √(8γ/ρR³) at the γ
/// asked, fitted on the mean D_z of four seeds (0.948; single seeds read 0.83–0.99, since
/// each melt is its own packing). Larger drops are stiffer than a liquid: 1.13–1.30× at
/// 10Δx, 1.56× at 14Δx (the cold packing's elasticity, docs/validation.md); `akinci2013` holds
/// from 8Δx to 14Δx (above), and no one model holds at every size, which is why the full item
/// is not met.
#[test]
fn a_small_drop_rings_at_the_capillary_frequency() {
    let ratio = oscillation::oscillation(Options::quick()).expect("an l = 2 oscillation is fitted");
    println!("6Δx drop: ω / √(8γ/ρR³) = {ratio:.3}");
    assert!((ratio - 1.0).abs() < 0.1, "ω is {ratio:.3} × the capillary frequency");
}

/// Ask θ, get θ, with contact lines that move by themselves: on a smooth wall
/// (`simulation.boundary = "smooth"`, whose own measured curve converts the angle), with no
/// kicks and no plate friction, drops asked for 100° and 75° and started 25° flatter and 25°
/// taller settle within ±5° of the angle (their mean) and within 10° of each other
/// (docs/validation.md, "Smooth walls": on particle walls the same starts at 0.85 stay 14–43°
/// apart). Reduced: a 9Δx drop for 5 s, where the sweep's drop was 11Δx for 7 s.
#[test]
fn on_a_smooth_wall_a_drop_left_alone_settles_at_the_angle_asked() {
    for asked in [100.0f64, 75.0] {
        let case = contact::Unagitated {
            adhesion: format!("contact_angle_deg = {asked}"),
            c_fluid: -1400.0,
            cells: 9.0,
            starts: vec![contact::Start::Cap(asked - 25.0), contact::Start::Cap(asked + 25.0)],
            viscosity: 2e-4,
            duration: 5.0,
            boundary: sph_core::wall::BoundaryMethod::Smooth,
            dt: 0.002,
            jitter: 0.0,
        };
        let ended = contact::settle_unagitated(Options::default(), &case);
        let [flatter, taller] = [0, 1].map(|k| match &ended[k].angle {
            Ok((cap, sphere)) => 0.5 * (cap + sphere),
            Err(e) => panic!("{asked}°: {e}"),
        });
        let (mean, apart) = (0.5 * (flatter + taller), (taller - flatter).abs());
        println!(
            "asked {asked}° (c_σβ/c_ββ = {:.4}): {:.0}° → {flatter:.1}°, {:.0}° → {taller:.1}°; mean {mean:.1}°, {apart:.1}° apart",
            ended[0].ratio,
            asked - 25.0,
            asked + 25.0
        );
        assert!(flatter.is_finite() && taller.is_finite(), "{asked}°: a start broke up");
        assert!((mean - asked).abs() <= 5.0, "asked {asked}°, got {mean:.1}°");
        assert!(apart <= 10.0, "{asked}°: the starts end {apart:.1}° apart");
    }
}

//! The interaction-force validations of SPEC §10, printed as the Markdown tables of
//! docs/validation.md (the drivers live in tests/common/validation.rs, shared with the CI
//! tests):
//!
//!   cargo run --release --example validate -- cube          # cube → sphere, k × model
//!   cargo run --release --example validate -- laplace       # Young–Laplace, two resolutions
//!   cargo run --release --example validate -- oscillation   # l = 2 frequency
//!   cargo run --release --example validate -- contact       # contact-angle sweep
//!   cargo run --release --example validate -- all
//!
//! `--quick` runs the shorter, smaller versions that tests/surface_tension.rs checks;
//! `--kernel cubic` and `--xsph 0.2` change every run's kernel pair and XSPH.

#[path = "../tests/common/validation.rs"]
mod validation;

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let quick = args.iter().any(|a| a == "--quick");
    let what = args.first().filter(|a| !a.starts_with("--")).map(String::as_str).unwrap_or("all");
    let known = ["cube", "laplace", "oscillation", "contact", "all"];
    if !known.contains(&what) {
        eprintln!(
            "unknown validation `{what}`; choose one of {known:?} (and optionally --quick, --kernel K, --xsph E)"
        );
        std::process::exit(2);
    }
    if what == "cube" || what == "all" {
        validation::cube_to_sphere(quick);
    }
    if what == "laplace" || what == "all" {
        validation::young_laplace(quick);
    }
    if what == "oscillation" || what == "all" {
        validation::oscillation(quick);
    }
    if what == "contact" || what == "all" {
        validation::contact_angles(quick);
    }
}

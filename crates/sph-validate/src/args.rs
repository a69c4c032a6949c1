//! The drivers' knobs on the command line of the process that runs them (examples/validate.rs
//! documents each one). They are read where they are used, not parsed up front, so that a
//! driver's defaults stay beside the code they tune; under `cargo test` none of them is given
//! and every driver runs its defaults.

/// The kernel pair of every validation run unless the example's command line says otherwise:
/// with Poly6/Spiky a relaxed drop keeps about 1e-2 of its peak kinetic energy (defect (b) of
/// docs/validation.md), with the cubic spline it decays below 1e-3.
const KERNEL: &str = "cubic";

/// Extra `[simulation]` lines for every run, from the command line of the example
/// (`--kernel poly6_spiky` → `kernel = "poly6_spiky"`, `--xsph 0.2` → `xsph = 0.2`,
/// `--dpd-weights A,B` → `dpd = { a = A, b = B }`, `--boundary smooth` → `boundary = "smooth"`, `--solver "max_density_error = 0.001"` →
/// `solver = { max_density_error = 0.001 }`).
pub(crate) fn simulation_extra() -> String {
    let args: Vec<String> = std::env::args().collect();
    let mut extra = String::new();
    if !args.iter().any(|a| a == "--kernel") {
        extra += &format!("kernel = \"{KERNEL}\"\n");
    }
    for pair in args.windows(2) {
        match pair[0].as_str() {
            "--kernel" => extra += &format!("kernel = \"{}\"\n", pair[1]),
            "--xsph" => extra += &format!("xsph = {}\n", pair[1]),
            "--boundary" => extra += &format!("boundary = \"{}\"\n", pair[1]),
            "--solver" => extra += &format!("solver = {{ {} }}\n", pair[1]),
            "--dpd-weights" => {
                let (a, b) = pair[1].split_once(',').expect("--dpd-weights A,B");
                extra += &format!("dpd = {{ a = {a}, b = {b} }}\n");
            }
            _ => {}
        }
    }
    extra
}

/// A comma-separated list after `flag` on the example's command line (`--radii 8,12`).
pub(crate) fn list_argument(flag: &str) -> Option<Vec<f32>> {
    text_argument(flag)?.split(',').map(|v| v.trim().parse().ok()).collect()
}

/// The text after `flag` on the example's command line (`--models cosine,dpd`).
pub fn text_argument(flag: &str) -> Option<String> {
    let args: Vec<String> = std::env::args().collect();
    let at = args.iter().position(|a| a == flag)?;
    args.get(at + 1).cloned()
}

/// Every value after a `--set` on the example's command line (`--set 'interaction[1].c=-2e4'`),
/// as scene overrides for the scene checks.
pub fn set_arguments() -> Vec<String> {
    let args: Vec<String> = std::env::args().collect();
    args.windows(2).filter(|pair| pair[0] == "--set").map(|pair| pair[1].clone()).collect()
}

/// The first number after `flag` (`--k 1.4`).
pub(crate) fn scalar_argument(flag: &str) -> Option<f32> {
    list_argument(flag).and_then(|v| v.first().copied())
}

/// `--jitter J` on the example's command line: the Young–Laplace drops' lattice jitter.
pub(crate) fn jitter_argument() -> Option<f32> {
    list_argument("--jitter").and_then(|v| v.first().copied())
}

/// Whether `flag` is on the example's command line (`--layers`).
pub(crate) fn flag_argument(flag: &str) -> bool {
    std::env::args().any(|a| a == flag)
}

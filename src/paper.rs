//! The paper's scenes (Table 1 of Yang et al. 2016) as sphrs ships them: for each, the reduced
//! size its example runs at by default (`cargo run --release --example NAME`; `--full` runs
//! it at Table 1's particle count), the simulated time where its action is, and Table 1's
//! figures. The examples, `sphrs soak` and the per-scene benches (benches/scenes.rs) all read
//! this table.

/// Table 1's figures for a scene (GTX 980, PCISPH).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Table1 {
    /// Particles (fluid + boundary), as the paper prints them.
    pub particles: &'static str,
    /// Steps per frame.
    pub steps_per_frame: u32,
    /// Milliseconds per frame.
    pub ms_per_frame: f64,
}

/// One paper scene.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PaperScene {
    /// The scene's name: scenes/NAME.toml, examples/NAME.rs.
    pub name: &'static str,
    /// The overrides of the reduced size (empty: the scene as written is already two-core work).
    pub reduced: &'static [&'static str],
    /// The overrides that bring the scene to Table 1's particle count (empty: the scene as
    /// written): `--full` in the examples, `SPHRS_BENCH_FULL=1` in the benches.
    pub full: &'static [&'static str],
    /// Why that size.
    pub size_note: &'static str,
    /// Simulated time (s) where the scene's action is: benches skip to it.
    pub action: f64,
    /// Table 1.
    pub table1: Table1,
}

/// The seven paper scenes.
pub const PAPER_SCENES: &[PaperScene] = &[
    PaperScene {
        name: "egg",
        reduced: &["simulation.particle_spacing=0.0025"],
        full: &["simulation.substeps=200"],
        size_note: "Δx = 2.5 mm, twice the paper-size spacing: ~3.3k fluid and ~33k boundary particles",
        action: 0.5,
        table1: Table1 { particles: "180k", steps_per_frame: 3, ms_per_frame: 30.0 },
    },
    PaperScene {
        name: "water_crown",
        reduced: &["simulation.duration=0.5"],
        full: &[],
        size_note: "the scene's own Δx = 5.9 mm (~250k particles; coarser, the crown wall does not rise a drop diameter), its first 0.5 s",
        action: 0.05,
        table1: Table1 { particles: "232k", steps_per_frame: 2, ms_per_frame: 52.0 },
    },
    PaperScene {
        name: "cherry_sauce",
        reduced: &[],
        full: &[],
        size_note: "the scene as written (Δx = 5.9 mm, the paper's): coarser, the sauce sprays off the ball",
        action: 2.0,
        table1: Table1 { particles: "10k–40k", steps_per_frame: 1, ms_per_frame: 14.6 },
    },
    PaperScene {
        name: "wetting",
        reduced: &[],
        full: &[],
        size_note: "the scene as written (13.3k fluid particles on smooth strips; the paper's 9k)",
        action: 0.005,
        table1: Table1 { particles: "9k", steps_per_frame: 2, ms_per_frame: 12.5 },
    },
    PaperScene {
        name: "dripping_tap",
        reduced: &[],
        full: &[],
        size_note: "the scene as written: only the water in the nozzle and in flight is simulated (0–7k)",
        action: 3.0,
        table1: Table1 { particles: "0k–7k", steps_per_frame: 2, ms_per_frame: 16.5 },
    },
    PaperScene {
        name: "blowing_bubbles",
        reduced: &[],
        full: &[],
        size_note: "the scene as written (the paper's 0–7k)",
        action: 0.5,
        table1: Table1 { particles: "0k–7k", steps_per_frame: 2, ms_per_frame: 25.6 },
    },
    PaperScene {
        name: "popping_bubbles",
        reduced: &[],
        full: &[
            "bubble[0].radius=0.135",
            "bubble[0].centre=[0.099,0.099,0.099]",
            "bubble[1].radius=0.135",
            "bubble[1].centre=[0.099,-0.099,-0.099]",
            "bubble[2].radius=0.135",
            "bubble[2].centre=[-0.099,0.099,-0.099]",
            "bubble[3].radius=0.135",
            "bubble[3].centre=[-0.099,-0.099,0.099]",
        ],
        size_note: "four bubbles of radius 6Δx (3.6k particles; `--full`: radius 13.5Δx, 41.6k)",
        action: 0.5,
        table1: Table1 { particles: "41k", steps_per_frame: 2, ms_per_frame: 40.5 },
    },
];

/// The paper scene called `name`.
pub fn paper_scene(name: &str) -> Option<&'static PaperScene> {
    PAPER_SCENES.iter().find(|s| s.name == name)
}

//! Checkpoints: the complete state of a run in one versioned binary file, so that a run killed
//! at hour three resumes where it was instead of starting again (docs/reliability.md).
//!
//! A checkpoint holds the scene as run (overrides applied), the host loop's state (time, step
//! and frame counters, the Δt controller's last figures, the divergence watch, each emitter's
//! progress, each bubble's film bookkeeping, the pops still due, the next free id) and every
//! particle array of the backend in the order its next step starts from. Everything else a run
//! needs (kernels, tables, colliders, keyframed motions) is a function of the scene and is
//! rebuilt from it; the only random numbers sphrs draws are the fill jitter's, drawn when the
//! scene is built from its seed. On the CPU a resumed run therefore computes bit for bit what
//! the uninterrupted one would have.
//!
//! The layout ([`codec`]): the magic `SPHRSCKP`, the format version (u32) and the version of
//! sphrs that wrote it — a header every format keeps — then the backend's name, the scene as
//! JSON, the host state, the fluid arrays, the boundary arrays, and an FNV-1a checksum of all
//! that. A file of another format, a damaged or cut-short file, and a checkpoint of another
//! scene are refused with a message that says which.

pub mod codec;

use super::Removed;
use super::divergence::DivergenceWatch;
use crate::backend::StepStats;
use crate::bubbles::Bubble;
use crate::emitter::Emitter;
use crate::particles::{BoundaryParticles, FluidParticles};
use crate::scene::Scene;
use codec::{DecodeError, Decoder, Encoder, checksum};
use std::path::Path;

/// The first bytes of every checkpoint.
pub const MAGIC: &[u8; 8] = b"SPHRSCKP";
/// The layout this build writes and reads.
pub const FORMAT_VERSION: u32 = 1;
/// A run directory's checkpoint (`sphrs run --checkpoint-every`, `--resume`).
pub const FILE_NAME: &str = crate::io::output::CHECKPOINT_FILE;
/// The largest checkpoint read (bytes): about 200 million particles.
pub const MAX_CHECKPOINT_BYTES: u64 = 16 << 30;
/// The sphrs version that writes checkpoints.
pub const WRITTEN_BY: &str = env!("CARGO_PKG_VERSION");

/// Why a checkpoint cannot be read or resumed.
#[derive(Debug, thiserror::Error, Clone, PartialEq)]
pub enum CheckpointError {
    /// The file cannot be read.
    #[error("cannot read the checkpoint {path}: {message}")]
    Io {
        /// The file.
        path: String,
        /// Why.
        message: String,
    },
    /// Not a checkpoint at all.
    #[error("{path} is not an sphrs checkpoint (it does not begin with `SPHRSCKP`)")]
    NotACheckpoint {
        /// The file.
        path: String,
    },
    /// A checkpoint of a format this build does not read.
    #[error(
        "{path} is checkpoint format {found} (written by sphrs {written_by}); this sphrs ({WRITTEN_BY}) reads \
         format {FORMAT_VERSION} only: rerun the scene from its start, or resume with the sphrs that wrote it"
    )]
    Format {
        /// The file.
        path: String,
        /// Its format version.
        found: u32,
        /// The version of sphrs that wrote it.
        written_by: String,
    },
    /// Cut short, or changed since it was written.
    #[error("the checkpoint {path} is damaged ({detail}); resume from an earlier copy, or rerun from the start")]
    Damaged {
        /// The file.
        path: String,
        /// What is wrong, and where.
        detail: String,
    },
    /// Of another scene than the one given, or its scene no longer builds to the state it holds.
    #[error("the checkpoint {path} cannot resume this run: {message}")]
    Mismatch {
        /// The file.
        path: String,
        /// What differs.
        message: String,
    },
}

/// The host loop's state (the part of a run that is not particle arrays).
#[derive(Clone, Debug)]
pub(crate) struct HostState {
    pub time: f64,
    pub steps: u64,
    pub frame: u64,
    pub next_id: u32,
    pub watch: DivergenceWatch,
    pub last: StepStats,
    pub emitters: Vec<EmitterProgress>,
    pub bubbles: Vec<BubbleProgress>,
    pub pending_pops: Vec<(f64, usize)>,
    pub removed: Removed,
}

/// What an emitter has done so far.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct EmitterProgress {
    pub travelled: Option<f64>,
    pub emitted: u64,
    pub stopped_by_capacity: bool,
}

impl EmitterProgress {
    pub fn of(e: &Emitter) -> Self {
        Self { travelled: e.travelled, emitted: e.emitted, stopped_by_capacity: e.stopped_by_capacity }
    }

    pub fn restore(self, e: &mut Emitter) {
        (e.travelled, e.emitted, e.stopped_by_capacity) = (self.travelled, self.emitted, self.stopped_by_capacity);
    }
}

/// A bubble's film bookkeeping as of the last detection.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct BubbleProgress {
    pub surface_count: u64,
    pub film_fraction: f32,
    pub overfull: bool,
    pub popped: bool,
}

impl BubbleProgress {
    pub fn of(b: &Bubble) -> Self {
        Self {
            surface_count: b.surface_count as u64,
            film_fraction: b.film_fraction,
            overfull: b.overfull,
            popped: b.popped,
        }
    }

    pub fn restore(self, b: &mut Bubble) {
        b.surface_count = self.surface_count as usize;
        (b.film_fraction, b.overfull, b.popped) = (self.film_fraction, self.overfull, self.popped);
    }
}

/// The complete state of a run at a frame's end ([`crate::Simulation::checkpoint`]).
#[derive(Clone, Debug)]
pub struct Checkpoint {
    /// Where it was read from, for messages ("in memory" for one not read from a file).
    pub(crate) origin: String,
    pub(crate) written_by: String,
    pub(crate) backend: String,
    pub(crate) scene: Scene,
    pub(crate) host: HostState,
    pub(crate) fluid: FluidParticles,
    pub(crate) boundary: BoundaryParticles,
}

impl Checkpoint {
    /// The scene it continues.
    pub fn scene(&self) -> &Scene {
        &self.scene
    }

    /// Frames done.
    pub fn frame(&self) -> u64 {
        self.host.frame
    }

    /// Simulated time (s).
    pub fn time(&self) -> f64 {
        self.host.time
    }

    /// Steps done.
    pub fn steps(&self) -> u64 {
        self.host.steps
    }

    /// Fluid particles.
    pub fn fluid_len(&self) -> usize {
        self.fluid.len()
    }

    /// The backend that wrote it.
    pub fn backend(&self) -> &str {
        &self.backend
    }

    /// The sphrs version that wrote it.
    pub fn written_by(&self) -> &str {
        &self.written_by
    }

    /// Where it was read from.
    pub fn origin(&self) -> &str {
        &self.origin
    }

    /// The error for a checkpoint that does not fit what its scene builds now.
    pub(crate) fn mismatch(&self, message: String) -> CheckpointError {
        CheckpointError::Mismatch { path: self.origin.clone(), message }
    }

    /// The file's bytes.
    pub fn encode(&self) -> Vec<u8> {
        let mut e = Encoder::default();
        e.put_raw(MAGIC);
        e.put(FORMAT_VERSION);
        e.put_str(&self.written_by);
        e.put_str(&self.backend);
        e.put_str(&serde_json::to_string(&self.scene).expect("a scene serializes"));
        encode_host(&mut e, &self.host);
        encode_fluid(&mut e, &self.fluid);
        encode_boundary(&mut e, &self.boundary);
        e.finish()
    }

    /// Decodes a checkpoint's bytes; `path` names it in errors.
    pub fn decode(bytes: &[u8], path: &str) -> Result<Self, CheckpointError> {
        let path = path.to_owned();
        if bytes.len() < MAGIC.len() || &bytes[..MAGIC.len()] != MAGIC {
            return Err(CheckpointError::NotACheckpoint { path });
        }
        let damaged = |e: DecodeError| {
            let detail = match e {
                DecodeError::Truncated { what, at } => format!("it ends before its {what}, at byte {at}"),
                DecodeError::Invalid { what, at } => format!("its {what} at byte {at} is not valid"),
            };
            CheckpointError::Damaged { path: path.clone(), detail }
        };
        let mut header = Decoder::new(&bytes[MAGIC.len()..]);
        let found = header.get::<u32>("format version").map_err(damaged)?;
        let written_by = header.get_str("writer's version").map_err(damaged)?;
        if found != FORMAT_VERSION {
            return Err(CheckpointError::Format { path, found, written_by });
        }
        let Some(body_len) = bytes.len().checked_sub(8).filter(|&n| n >= MAGIC.len()) else {
            return Err(damaged(DecodeError::Truncated { what: "checksum", at: bytes.len() }));
        };
        let (body, sum) = bytes.split_at(body_len);
        if checksum(body) != u64::from_le_bytes(sum.try_into().expect("8 bytes")) {
            let detail = format!("its checksum does not match its {} bytes: cut short or changed", bytes.len());
            return Err(CheckpointError::Damaged { path, detail });
        }
        let mut d = Decoder::new(body);
        d.raw(MAGIC.len() + 4, "header").map_err(damaged)?;
        d.get_str("writer's version").map_err(damaged)?;
        let backend = d.get_str("backend name").map_err(damaged)?;
        let at = d.position();
        let json = d.get_str("scene").map_err(damaged)?;
        let scene = serde_json::from_str(&json)
            .map_err(|e| damaged(DecodeError::Invalid { what: "scene", at }).with_detail(&e.to_string()))?;
        let host = decode_host(&mut d).map_err(damaged)?;
        let fluid = decode_fluid(&mut d).map_err(damaged)?;
        let boundary = decode_boundary(&mut d).map_err(damaged)?;
        if d.position() != body.len() {
            return Err(damaged(DecodeError::Invalid {
                what: "end (bytes follow the boundary arrays)",
                at: d.position(),
            }));
        }
        Ok(Self { origin: path, written_by, backend, scene, host, fluid, boundary })
    }

    /// Writes the checkpoint to `path` atomically (a temporary file renamed over it), so a
    /// kill during the write leaves the previous checkpoint whole.
    pub fn write(&self, path: &Path) -> std::io::Result<()> {
        let bytes = self.encode();
        crate::io::write_atomically(path, |p| std::fs::write(p, &bytes))
    }

    /// Reads and decodes the checkpoint at `path` (a regular file under
    /// [`MAX_CHECKPOINT_BYTES`]).
    pub fn read(path: &Path) -> Result<Self, CheckpointError> {
        let name = path.display().to_string();
        let bytes = crate::io::read_bounded(path, MAX_CHECKPOINT_BYTES)
            .map_err(|message| CheckpointError::Io { path: name.clone(), message })?;
        Self::decode(&bytes, &name)
    }

    /// The first difference between the checkpoint's scene and `scene` (as key path and the two
    /// values), or None when they are the same scene.
    pub fn scene_difference(&self, scene: &Scene) -> Option<String> {
        let ours = serde_json::to_value(&self.scene).expect("a scene serializes");
        let theirs = serde_json::to_value(scene).expect("a scene serializes");
        first_difference(&ours, &theirs, String::new())
            .map(|(key, a, b)| format!("`{key}` is {a} in the checkpoint's scene and {b} in the scene given"))
    }
}

impl CheckpointError {
    fn with_detail(self, more: &str) -> Self {
        match self {
            Self::Damaged { path, detail } => Self::Damaged { path, detail: format!("{detail}: {more}") },
            other => other,
        }
    }
}

/// Depth-first, in key order: the first key path where `a` and `b` differ.
fn first_difference(a: &serde_json::Value, b: &serde_json::Value, path: String) -> Option<(String, String, String)> {
    use serde_json::Value;
    let join = |key: &str| if path.is_empty() { key.to_owned() } else { format!("{path}.{key}") };
    let show = |v: Option<&Value>| v.map_or_else(|| "absent".to_owned(), shown);
    match (a, b) {
        (Value::Object(x), Value::Object(y)) => {
            let mut keys: Vec<&String> = x.keys().chain(y.keys()).collect();
            keys.sort();
            keys.dedup();
            keys.into_iter().find_map(|k| match (x.get(k), y.get(k)) {
                (Some(p), Some(q)) => first_difference(p, q, join(k)),
                (p, q) => Some((join(k), show(p), show(q))),
            })
        }
        (Value::Array(x), Value::Array(y)) if x.len() == y.len() => {
            x.iter().zip(y).enumerate().find_map(|(i, (p, q))| first_difference(p, q, format!("{path}[{i}]")))
        }
        (Value::Array(x), Value::Array(y)) => {
            Some((path, format!("{} entries", x.len()), format!("{} entries", y.len())))
        }
        _ if a == b => None,
        _ => Some((path, shown(a), shown(b))),
    }
}

/// A value as the scene file would spell it: scene floats are f32, so one that is an f32
/// widened shows as that f32 (0.1, not 0.10000000149011612).
fn shown(v: &serde_json::Value) -> String {
    match v.as_f64() {
        Some(x) if v.is_f64() && (x as f32) as f64 == x => (x as f32).to_string(),
        _ => v.to_string(),
    }
}

fn encode_host(e: &mut Encoder, h: &HostState) {
    e.put(h.time);
    e.put(h.steps);
    e.put(h.frame);
    e.put(h.next_id);
    e.put(h.watch.unconverged_run);
    e.put(h.watch.guarded_run);
    let s = &h.last;
    e.put(s.step);
    e.put(s.dt);
    e.put(s.iterations);
    e.put(s.max_density_error);
    e.put(s.mean_density_error);
    e.put(s.max_speed);
    e.put(s.wall_corrections);
    e.put(s.left_domain);
    s.wall_force.iter().for_each(|&f| e.put(f));
    e.put(h.emitters.len() as u64);
    for p in &h.emitters {
        e.put(p.travelled.is_some());
        e.put(p.travelled.unwrap_or(0.0));
        e.put(p.emitted);
        e.put(p.stopped_by_capacity);
    }
    e.put(h.bubbles.len() as u64);
    for b in &h.bubbles {
        e.put(b.surface_count);
        e.put(b.film_fraction);
        e.put(b.overfull);
        e.put(b.popped);
    }
    e.put(h.pending_pops.len() as u64);
    for &(time, k) in &h.pending_pops {
        e.put(time);
        e.put(k as u64);
    }
    e.put(h.removed.popped);
    e.put(h.removed.left_domain);
}

fn decode_host(d: &mut Decoder<'_>) -> Result<HostState, DecodeError> {
    let (time, steps, frame, next_id) = (d.get("time")?, d.get("step count")?, d.get("frame")?, d.get("next id")?);
    let watch =
        DivergenceWatch { unconverged_run: d.get("divergence watch")?, guarded_run: d.get("divergence watch")? };
    let mut last = StepStats {
        step: d.get("last step")?,
        dt: d.get("last step")?,
        iterations: d.get("last step")?,
        max_density_error: d.get("last step")?,
        mean_density_error: d.get("last step")?,
        max_speed: d.get("last step")?,
        wall_corrections: d.get("last step")?,
        left_domain: d.get("last step")?,
        ..StepStats::default()
    };
    for f in &mut last.wall_force {
        *f = d.get("last step")?;
    }
    let n = d.count(18, "emitters")?;
    let emitters = (0..n)
        .map(|_| {
            let has = d.get::<bool>("emitter")?;
            let travelled = d.get::<f64>("emitter")?;
            Ok(EmitterProgress {
                travelled: has.then_some(travelled),
                emitted: d.get("emitter")?,
                stopped_by_capacity: d.get("emitter")?,
            })
        })
        .collect::<Result<_, DecodeError>>()?;
    let n = d.count(14, "bubbles")?;
    let bubbles = (0..n)
        .map(|_| {
            Ok(BubbleProgress {
                surface_count: d.get("bubble")?,
                film_fraction: d.get("bubble")?,
                overfull: d.get("bubble")?,
                popped: d.get("bubble")?,
            })
        })
        .collect::<Result<_, DecodeError>>()?;
    let n = d.count(16, "pops")?;
    let pending_pops = (0..n)
        .map(|_| Ok((d.get::<f64>("pop")?, d.get::<u64>("pop")? as usize)))
        .collect::<Result<_, DecodeError>>()?;
    let removed = Removed { popped: d.get("removal counts")?, left_domain: d.get("removal counts")? };
    Ok(HostState { time, steps, frame, next_id, watch, last, emitters, bubbles, pending_pops, removed })
}

fn encode_fluid(e: &mut Encoder, f: &FluidParticles) {
    e.put_slice(&f.position);
    e.put_slice(&f.velocity);
    e.put_slice(&f.id);
    e.put_slice(&f.phase);
    e.put_slice(&f.density);
    e.put_slice(&f.pressure);
    e.put_slice(&f.body);
    e.put_slice(&f.surface);
    e.put_slice(&f.film);
    e.put_slice(&f.film_phase);
}

fn decode_fluid(d: &mut Decoder<'_>) -> Result<FluidParticles, DecodeError> {
    let position = d.get_vec("fluid positions")?;
    let n = position.len();
    Ok(FluidParticles {
        position,
        velocity: d.get_vec_of(n, "fluid velocities")?,
        id: d.get_vec_of(n, "fluid ids")?,
        phase: d.get_vec_of(n, "fluid phases")?,
        density: d.get_vec_of(n, "fluid densities")?,
        pressure: d.get_vec_of(n, "fluid pressures")?,
        body: d.get_vec_of(n, "fluid bodies")?,
        surface: d.get_vec_of(n, "fluid surface flags")?,
        film: d.get_vec_of(n, "fluid film fractions")?,
        film_phase: d.get_vec_of(n, "fluid film phases")?,
    })
}

fn encode_boundary(e: &mut Encoder, b: &BoundaryParticles) {
    e.put_slice(&b.position);
    e.put_slice(&b.volume);
    e.put_slice(&b.id);
    e.put_slice(&b.phase);
    e.put_slice(&b.velocity);
    e.put_slice(&b.solid);
    e.put_slice(&b.rest_position);
}

fn decode_boundary(d: &mut Decoder<'_>) -> Result<BoundaryParticles, DecodeError> {
    let position = d.get_vec("boundary positions")?;
    let n = position.len();
    let mut b = BoundaryParticles {
        position,
        volume: d.get_vec_of(n, "boundary volumes")?,
        id: d.get_vec_of(n, "boundary ids")?,
        phase: d.get_vec_of(n, "boundary phases")?,
        velocity: d.get_vec_of(n, "boundary velocities")?,
        solid: d.get_vec_of(n, "boundary solids")?,
        rest_position: Vec::new(),
    };
    let at = d.position();
    b.rest_position = d.get_vec("boundary rest positions")?;
    if !b.rest_position.is_empty() && b.rest_position.len() != n {
        return Err(DecodeError::Invalid { what: "boundary rest positions", at });
    }
    Ok(b)
}

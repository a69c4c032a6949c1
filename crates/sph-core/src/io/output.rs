//! A run's output directory: `frames/frame_NNNNN.{ply,vtp}`, the ParaView series
//! `frames.pvd` and `stats.jsonl` (one JSON object per frame). Frames and the series are
//! written atomically ([`super::write_atomically`]); a directory holding another run's output
//! is refused unless the caller clears it ([`RunDirectory`]).

use super::{Snapshot, ply, vtk, write_atomically};
use crate::error::SimulationError;
use serde::{Deserialize, Serialize};
use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};

/// A frame file format.
#[derive(Clone, Copy, Debug, Serialize, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum FrameFormat {
    /// Binary little-endian PLY (Blender, Houdini, MeshLab).
    Ply,
    /// VTK XML PolyData `.vtp` plus a `.pvd` series (ParaView).
    Vtk,
}

/// What an output directory holds of a run: the files sphrs writes there, by pattern, so that
/// clearing one never touches a user's other files.
#[derive(Debug, Default)]
pub struct RunDirectory {
    /// The run files found (frames, series, stats log, scene copy, previews).
    pub files: Vec<PathBuf>,
}

impl RunDirectory {
    /// The run files under `dir` (none when it does not exist).
    pub fn scan(dir: &Path) -> Self {
        let mut files = Vec::new();
        for top in ["stats.jsonl", "scene.json", "frames.pvd", "preview.mp4"] {
            let path = dir.join(top);
            if path.is_file() {
                files.push(path);
            }
        }
        let ours = |sub: &str, name: &str| match sub {
            "frames" => {
                (name.starts_with("frame_") && (name.ends_with(".ply") || name.ends_with(".vtp")))
                    || name == "frames.pvd"
            }
            _ => name.starts_with("frame_") && name.ends_with(".png") || name == "contact_sheet.png",
        };
        for sub in ["frames", "preview"] {
            let Ok(entries) = std::fs::read_dir(dir.join(sub)) else { continue };
            for entry in entries.flatten() {
                let name = entry.file_name().to_string_lossy().into_owned();
                if entry.file_type().is_ok_and(|t| t.is_file()) && (ours(sub, &name) || name.ends_with(".partial")) {
                    files.push(entry.path());
                }
            }
        }
        files.sort();
        Self { files }
    }

    /// Whether another run's output is there.
    pub fn holds_a_run(&self) -> bool {
        !self.files.is_empty()
    }

    /// Removes the run files found.
    pub fn clear(&self) -> Result<(), SimulationError> {
        self.files.iter().try_for_each(|f| std::fs::remove_file(f).map_err(|e| io_error(f, e)))
    }
}

/// Writes frames, the series index and the stats log of one run.
pub struct FrameWriter {
    dir: PathBuf,
    formats: Vec<FrameFormat>,
    pvd: vtk::PvdWriter,
    stats: BufWriter<File>,
}

fn io_error(path: &Path, e: std::io::Error) -> SimulationError {
    SimulationError::Io { path: path.display().to_string(), message: e.to_string() }
}

impl FrameWriter {
    /// Creates `dir/frames/` and `dir/stats.jsonl` (replacing an earlier run's log).
    pub fn create(dir: impl Into<PathBuf>, formats: &[FrameFormat]) -> Result<Self, SimulationError> {
        let dir = dir.into();
        let frames = dir.join("frames");
        std::fs::create_dir_all(&frames).map_err(|e| io_error(&frames, e))?;
        let stats_path = dir.join("stats.jsonl");
        let stats = File::create(&stats_path).map_err(|e| io_error(&stats_path, e))?;
        Ok(Self { dir, formats: formats.to_vec(), pvd: vtk::PvdWriter::new(), stats: BufWriter::new(stats) })
    }

    /// The output directory.
    pub fn dir(&self) -> &Path {
        &self.dir
    }

    /// Writes frame `index` in every format (and updates `frames.pvd` for VTK).
    pub fn write_frame(&mut self, index: u64, snap: &Snapshot) -> Result<(), SimulationError> {
        for format in &self.formats {
            match format {
                FrameFormat::Ply => {
                    let path = self.dir.join(format!("frames/frame_{index:05}.ply"));
                    write_atomically(&path, |p| ply::write_ply(p, snap)).map_err(|e| io_error(&path, e))?;
                }
                FrameFormat::Vtk => {
                    let name = format!("frames/frame_{index:05}.vtp");
                    let path = self.dir.join(&name);
                    write_atomically(&path, |p| vtk::write_vtp(p, snap)).map_err(|e| io_error(&path, e))?;
                    self.pvd.push(snap.time, name);
                    let pvd = self.dir.join("frames.pvd");
                    write_atomically(&pvd, |p| self.pvd.write(p)).map_err(|e| io_error(&pvd, e))?;
                }
            }
        }
        Ok(())
    }

    /// Appends one line to `stats.jsonl` and flushes it, so the log survives a failed run.
    pub fn write_stats(&mut self, stats: &impl Serialize) -> Result<(), SimulationError> {
        let path = self.dir.join("stats.jsonl");
        let line = serde_json::to_string(stats).expect("stats serialize");
        writeln!(self.stats, "{line}").and_then(|_| self.stats.flush()).map_err(|e| io_error(&path, e))
    }
}

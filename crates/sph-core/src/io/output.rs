//! A run's output directory: `frames/frame_NNNNN.{ply,vtp}`, the ParaView series
//! `frames.pvd` and `stats.jsonl` (one JSON object per frame).

use super::{Snapshot, ply, vtk};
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
                    ply::write_ply(&path, snap).map_err(|e| io_error(&path, e))?;
                }
                FrameFormat::Vtk => {
                    let name = format!("frames/frame_{index:05}.vtp");
                    let path = self.dir.join(&name);
                    vtk::write_vtp(&path, snap).map_err(|e| io_error(&path, e))?;
                    self.pvd.push(snap.time, name);
                    let pvd = self.dir.join("frames.pvd");
                    self.pvd.write(&pvd).map_err(|e| io_error(&pvd, e))?;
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

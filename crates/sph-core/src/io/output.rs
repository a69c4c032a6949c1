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

/// The file name of a run directory's checkpoint (`sph_core::checkpoint`).
pub const CHECKPOINT_FILE: &str = "checkpoint.sphrs";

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
        for top in ["stats.jsonl", "scene.json", "frames.pvd", "preview.mp4", CHECKPOINT_FILE] {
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
            "meshes" => name.starts_with("frame_") && (name.ends_with(".ply") || name.ends_with(".obj")),
            _ => name.starts_with("frame_") && name.ends_with(".png") || name == "contact_sheet.png",
        };
        for sub in ["frames", "preview", "meshes"] {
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

    /// Continues the output of a run in `dir` that is resumed at frame `frame`: the stats log
    /// keeps its first `frame` records, the series its frames 0 to `frame`, and frame files
    /// after `frame` (written after the checkpoint, before the run stopped) are removed, so the
    /// directory holds one run, as if it had never stopped.
    pub fn resume(dir: impl Into<PathBuf>, formats: &[FrameFormat], frame: u64) -> Result<Self, SimulationError> {
        let dir = dir.into();
        let stats_path = dir.join("stats.jsonl");
        let bad_log = |message: String| SimulationError::Io { path: stats_path.display().to_string(), message };
        let text = super::read_bounded(&stats_path, super::MAX_INPUT_BYTES).map_err(bad_log)?;
        let text = String::from_utf8_lossy(&text);
        let kept: Vec<&str> = text.lines().take(frame as usize).collect();
        let mut pvd = vtk::PvdWriter::new();
        let series = formats.contains(&FrameFormat::Vtk);
        if series {
            pvd.push(0.0, "frames/frame_00000.vtp");
        }
        for (k, line) in kept.iter().enumerate() {
            let record: serde_json::Value = serde_json::from_str(line)
                .map_err(|e| bad_log(format!("line {} is not a frame record: {e}", k + 1)))?;
            let (index, time) = (record["frame"].as_u64(), record["time"].as_f64());
            let (Some(index), Some(time)) = (index, time) else {
                return Err(bad_log(format!("line {} has no frame index and time", k + 1)));
            };
            if index != k as u64 + 1 {
                return Err(bad_log(format!("line {} is frame {index}, not frame {}", k + 1, k + 1)));
            }
            if series {
                pvd.push(time, format!("frames/frame_{index:05}.vtp"));
            }
        }
        if kept.len() as u64 != frame {
            let message = format!("it holds {} frame records, the checkpoint is at frame {frame}", kept.len());
            return Err(bad_log(message));
        }
        let log: String = kept.iter().flat_map(|l| [*l, "\n"]).collect();
        write_atomically(&stats_path, |p| std::fs::write(p, &log)).map_err(|e| io_error(&stats_path, e))?;
        // Frames and their surfaces (`frame_NNNNN.ply`, `frame_NNNNN_water.obj`).
        let later = Self::scan_later(&dir, frame);
        for path in later {
            std::fs::remove_file(&path).map_err(|e| io_error(&path, e))?;
        }
        let stats = std::fs::OpenOptions::new().append(true).open(&stats_path).map_err(|e| io_error(&stats_path, e))?;
        if series {
            let path = dir.join("frames.pvd");
            write_atomically(&path, |p| pvd.write(p)).map_err(|e| io_error(&path, e))?;
        }
        Ok(Self { dir, formats: formats.to_vec(), pvd, stats: BufWriter::new(stats) })
    }

    /// The files of frames after `frame` in a run directory's `frames/` and `meshes/`.
    fn scan_later(dir: &Path, frame: u64) -> Vec<PathBuf> {
        let index =
            |name: &str| name.strip_prefix("frame_")?.split(|c: char| !c.is_ascii_digit()).next()?.parse::<u64>().ok();
        RunDirectory::scan(dir)
            .files
            .into_iter()
            .filter(|p| {
                let sub = p.parent().and_then(Path::file_name).is_some_and(|s| s == "frames" || s == "meshes");
                sub && p.file_name().and_then(|n| n.to_str()).and_then(index).is_some_and(|k| k > frame)
            })
            .collect()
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

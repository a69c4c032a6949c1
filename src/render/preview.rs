//! A run directory's previews, written frame by frame: `DIR/preview/frame_NNNNN.png` for each
//! frame, `DIR/preview/contact_sheet.png` at the end and `DIR/preview.mp4` when ffmpeg is
//! installed. Used by `sphrs render DIR` (frames read back from `DIR/frames/*.ply`) and by
//! `sphrs run --preview` (frames straight from the simulation).

use super::sheet::{self, MAX_SHEET_FRAMES};
use super::video::{self, VideoOutcome};
use super::{Camera, RenderError, Rendered, Style};
use image::RgbaImage;
use sph_core::io::Snapshot;
use std::path::{Path, PathBuf};

/// The previews' folder inside a run directory.
pub const PREVIEW_DIR: &str = "preview";

/// The contact sheet's file name inside [`PREVIEW_DIR`].
pub const SHEET_FILE: &str = "contact_sheet.png";

fn io_error(path: &Path, message: impl std::fmt::Display) -> RenderError {
    RenderError::Io { path: path.display().to_string(), message: message.to_string() }
}

/// Writes the previews of one run.
pub struct Preview {
    run_dir: PathBuf,
    camera: Camera,
    style: Style,
    /// Positions (0-based, in the order frames are added) that go on the contact sheet.
    picks: Vec<usize>,
    added: usize,
    thumbs: Vec<(RgbaImage, String)>,
    written: Vec<u64>,
}

/// What [`Preview::finish`] wrote.
#[derive(Clone, Debug)]
pub struct PreviewSummary {
    /// PNG frames written.
    pub frames: usize,
    /// The contact sheet (none without frames).
    pub sheet: Option<PathBuf>,
    /// The video, or why there is none.
    pub video: VideoOutcome,
}

impl Preview {
    /// Starts the previews of `run_dir`, of about `expected_frames` frames (it sets which
    /// frames go on the contact sheet).
    ///
    /// Creates `run_dir/preview/` and removes the `frame_*.png` and the video an earlier
    /// render left, so that the folder (and the video, read by pattern) holds this run only.
    pub fn create(run_dir: &Path, camera: Camera, style: Style, expected_frames: usize) -> Result<Self, RenderError> {
        let dir = run_dir.join(PREVIEW_DIR);
        std::fs::create_dir_all(&dir).map_err(|e| io_error(&dir, format!("cannot create the folder: {e}")))?;
        let entries = std::fs::read_dir(&dir).map_err(|e| io_error(&dir, format!("cannot list the folder: {e}")))?;
        for entry in entries.flatten() {
            let name = entry.file_name();
            let name = name.to_string_lossy();
            if name.starts_with("frame_") && name.ends_with(".png") {
                let path = entry.path();
                std::fs::remove_file(&path)
                    .map_err(|e| io_error(&path, format!("cannot remove an old preview: {e}")))?;
            }
        }
        let video = run_dir.join(video::VIDEO_FILE);
        if video.is_file() {
            std::fs::remove_file(&video).map_err(|e| io_error(&video, format!("cannot remove the old video: {e}")))?;
        }
        Ok(Self {
            run_dir: run_dir.to_path_buf(),
            camera,
            style,
            picks: sheet::pick_frames(expected_frames, MAX_SHEET_FRAMES),
            added: 0,
            thumbs: Vec::new(),
            written: Vec::new(),
        })
    }

    /// The camera in use.
    pub fn camera(&self) -> &Camera {
        &self.camera
    }

    /// The style in use.
    pub fn style(&self) -> &Style {
        &self.style
    }

    /// The path of frame `index`'s PNG.
    pub fn frame_path(&self, index: u64) -> PathBuf {
        self.run_dir.join(PREVIEW_DIR).join(format!("frame_{index:05}.png"))
    }

    /// Renders frame `index` and writes its PNG; keeps a thumbnail when the frame is one the
    /// contact sheet shows.
    pub fn add(&mut self, index: u64, snap: &Snapshot) -> Result<Rendered, RenderError> {
        let frame = super::render(snap, &self.camera, &self.style)?;
        let path = self.frame_path(index);
        frame.image.save(&path).map_err(|e| io_error(&path, format!("cannot write the PNG: {e}")))?;
        if self.picks.contains(&self.added) {
            let thumb = sheet::thumbnail(&frame.image, sheet::downscale_factor(frame.image.width()));
            self.thumbs.push((thumb, sheet::time_label(snap.time)));
        }
        self.added += 1;
        self.written.push(index);
        Ok(frame)
    }

    /// Writes the contact sheet and, when ffmpeg is installed, the video at `fps` frames per
    /// second (25 when `fps` is not a positive number).
    pub fn finish(self, fps: f32) -> Result<PreviewSummary, RenderError> {
        let fps = if fps.is_finite() && fps > 0.0 { fps } else { 25.0 };
        let sheet = match sheet::contact_sheet(&self.thumbs) {
            Some(img) => {
                let path = self.run_dir.join(PREVIEW_DIR).join(SHEET_FILE);
                img.save(&path).map_err(|e| io_error(&path, format!("cannot write the PNG: {e}")))?;
                Some(path)
            }
            None => None,
        };
        let video = video::encode_mp4(&self.run_dir, fps, &self.written);
        Ok(PreviewSummary { frames: self.written.len(), sheet, video })
    }
}

/// The frames a run wrote: `(index, path)` of every `run_dir/frames/frame_NNNNN.ply`, by index.
pub fn list_frames(run_dir: &Path) -> Result<Vec<(u64, PathBuf)>, RenderError> {
    if !run_dir.is_dir() {
        return Err(io_error(run_dir, "no such directory (give the --out directory of an earlier `sphrs run`)"));
    }
    let dir = run_dir.join("frames");
    let mut frames: Vec<(u64, PathBuf)> = match std::fs::read_dir(&dir) {
        Ok(entries) => entries
            .flatten()
            .filter_map(|e| {
                let name = e.file_name().to_string_lossy().into_owned();
                let index = name.strip_prefix("frame_")?.strip_suffix(".ply")?.parse().ok()?;
                Some((index, e.path()))
            })
            .collect(),
        Err(_) => Vec::new(),
    };
    if frames.is_empty() {
        return Err(io_error(
            &dir,
            "no frame_NNNNN.ply files: write them with `sphrs run SCENE --out DIR` (with \"ply\" in output.formats)",
        ));
    }
    frames.sort();
    Ok(frames)
}

/// Reads one PLY frame, with an error naming the file.
pub fn read_frame(path: &Path) -> Result<Snapshot, RenderError> {
    let bytes = sph_core::io::read_bounded(path, sph_core::io::MAX_INPUT_BYTES)
        .map_err(|e| io_error(path, format!("the frame {e}")))?;
    sph_core::io::ply::read_ply(&bytes).map_err(|e| io_error(path, format!("not a readable PLY frame: {e}")))
}

//! Reading scenes: TOML or JSON text → generic document → `--set` overrides → typed [`Scene`]
//! → validation. Errors carry the file, the line (located through the TOML parser's spans)
//! and the key path.

// Re-exported so that `load::Segment`, the type of the public `Override::path`, keeps its path.
pub use super::path::{Segment, display_path};
use super::{Scene, validate};
use crate::error::{Problem, SceneError};
use serde_json::Value;
use std::path::Path;
use std::str::FromStr;

/// Source language of a scene text.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SourceFormat {
    /// TOML (the shipped scenes; comments welcome).
    Toml,
    /// JSON (same schema; what Python dicts turn into).
    Json,
}

/// Scene text and where it came from.
#[derive(Clone, Debug)]
pub struct SceneSource {
    /// File path or a description such as `<dict>`.
    pub origin: String,
    /// TOML or JSON.
    pub format: SourceFormat,
    /// The text.
    pub text: String,
}

impl SceneSource {
    /// Reads a `.toml` or `.json` file.
    pub fn from_file(path: impl AsRef<Path>) -> Result<Self, SceneError> {
        let path = path.as_ref();
        let origin = path.display().to_string();
        let format = match path.extension().and_then(|e| e.to_str()) {
            Some("toml") => SourceFormat::Toml,
            Some("json") => SourceFormat::Json,
            _ => {
                return Err(SceneError::single(
                    origin,
                    "",
                    None,
                    "unknown scene file extension: expected .toml or .json",
                ));
            }
        };
        let bytes = crate::io::read_bounded(path, crate::io::MAX_SCENE_BYTES)
            .map_err(|e| SceneError::single(origin.clone(), "", None, e))?;
        let text = String::from_utf8(bytes)
            .map_err(|e| SceneError::single(origin.clone(), "", None, format!("is not UTF-8 text: {e}")))?;
        Ok(Self { origin, format, text })
    }

    /// Scene text held in memory.
    pub fn from_text(origin: impl Into<String>, format: SourceFormat, text: impl Into<String>) -> Self {
        Self { origin: origin.into(), format, text: text.into() }
    }

    /// Parses, applies overrides, deserializes and validates. Returns the scene and the
    /// validation warnings.
    pub fn load(&self, overrides: &[Override]) -> Result<(Scene, Vec<validate::Warning>), SceneError> {
        let mut doc = self.parse_document()?;
        for o in overrides {
            o.apply(&mut doc)?;
        }
        // A problem in a value an override wrote is reported against the override.
        let overridden = |path: &[Segment]| overrides.iter().find(|o| path.starts_with(&o.path));
        let locate = |path: &[Segment]| if overridden(path).is_some() { None } else { self.locate(path) };
        let attribute = |mut e: SceneError| {
            for p in &mut e.problems {
                if let Some(o) = overrides.iter().find(|o| related(&p.key, &display_path(&o.path))) {
                    p.message = format!("{} (set by --set {})", p.message, o.raw);
                }
            }
            e
        };
        let mut scene = deserialize(doc, &self.origin, &locate).map_err(attribute)?;
        if scene.name.is_none() {
            scene.name = Path::new(&self.origin).file_stem().and_then(|s| s.to_str()).map(str::to_owned);
        }
        // Mesh paths are relative to the scene file (a text with no file: to the working
        // directory).
        if let Some(dir) = Path::new(&self.origin).parent().filter(|_| Path::new(&self.origin).is_file()) {
            scene.resolve_paths(dir);
        }
        let warnings = validate::validate(&scene)
            .map_err(|issues| validate::issues_error(&self.origin, issues, &locate))
            .map_err(attribute)?;
        Ok((scene, warnings))
    }

    fn parse_document(&self) -> Result<Value, SceneError> {
        match self.format {
            SourceFormat::Toml => {
                let doc = toml::from_str::<toml::Value>(&self.text).map_err(|e| {
                    let line = e.span().map(|s| line_of(&self.text, s.start));
                    SceneError::single(&self.origin, "", line, format!("not valid TOML: {}", e.message().trim()))
                })?;
                // JSON has no NaN or ∞: converted, they would silently become "unset".
                let mut found = Vec::new();
                non_finite(&doc, &mut Vec::new(), &mut found);
                if !found.is_empty() {
                    let mut problems: Vec<Problem> = found
                        .into_iter()
                        .map(|(path, x)| Problem {
                            key: display_path(&path),
                            line: self.locate(&path),
                            message: not_finite(x),
                        })
                        .collect();
                    problems.sort_by_key(|p| p.line);
                    return Err(SceneError { origin: self.origin.clone(), problems });
                }
                Ok(serde_json::to_value(doc).expect("a TOML document of finite numbers is JSON"))
            }
            SourceFormat::Json => serde_json::from_str::<Value>(&self.text).map_err(|e| {
                // serde_json's message ends with " at line L column C"; give the line once.
                let message = e.to_string();
                let message = message.rfind(" at line ").map_or(message.as_str(), |at| &message[..at]).to_owned();
                let message = format!("not valid JSON (column {}): {message}", e.column());
                SceneError::single(&self.origin, "", Some(e.line()), message)
            }),
        }
    }

    /// The line of the deepest key of `path` present in the text (TOML through the parser's
    /// spans, JSON through [`json_locate`]). A problem with a value an override wrote has no
    /// line in the file.
    fn locate(&self, path: &[Segment]) -> Option<usize> {
        if self.format == SourceFormat::Json {
            return json_locate(&self.text, path).map(|offset| line_of(&self.text, offset));
        }
        use toml::de::{DeTable, DeValue};
        let root = DeTable::parse(&self.text).ok()?;
        let mut table: &DeTable = root.get_ref();
        let mut value: Option<&DeValue> = None;
        let mut best = None;
        for seg in path {
            match (seg, value) {
                (Segment::Key(k), None | Some(DeValue::Table(_))) => {
                    if let Some(DeValue::Table(t)) = value {
                        table = t;
                    }
                    let Some((key, v)) = table.get_key_value(k.as_str()) else { break };
                    best = Some(key.span().start);
                    value = Some(v.get_ref());
                }
                (Segment::Index(i), Some(DeValue::Array(a))) => {
                    let Some(item) = a.get(*i) else { break };
                    best = Some(item.span().start);
                    value = Some(item.get_ref());
                }
                _ => break,
            }
            if let Some(DeValue::Table(t)) = value {
                table = t;
            }
        }
        best.map(|offset| line_of(&self.text, offset))
    }
}

fn deserialize(doc: Value, origin: &str, locate: &dyn Fn(&[Segment]) -> Option<usize>) -> Result<Scene, SceneError> {
    serde_path_to_error::deserialize::<_, Scene>(doc).map_err(|e| {
        let mut path: Vec<Segment> = e
            .path()
            .iter()
            .filter_map(|s| match s {
                serde_path_to_error::Segment::Map { key } => Some(Segment::Key(key.clone())),
                serde_path_to_error::Segment::Seq { index } => Some(Segment::Index(*index)),
                _ => None,
            })
            .collect();
        let message = e.inner().to_string();
        // For an unknown or a missing key serde reports the enclosing table; point at the key
        // itself (a missing key has no line, but its name is its location).
        if let Some(rest) = message.strip_prefix("unknown field `").or_else(|| message.strip_prefix("missing field `"))
            && let Some(end) = rest.find('`')
        {
            let key = Segment::Key(rest[..end].to_owned());
            if path.last() != Some(&key) {
                path.push(key);
            }
        }
        let message = if message.starts_with("unknown field") {
            format!("{message} (unknown keys are errors; check the spelling against docs/scene-format.md)")
        } else {
            message
        };
        SceneError {
            origin: origin.to_owned(),
            problems: vec![Problem { line: locate(&path), key: display_path(&path), message }],
        }
    })
}

/// Byte offset of the deepest key (or array item) of `path` present in a JSON text. A small
/// scanner, because serde_json keeps no positions; it assumes the text already parsed.
pub fn json_locate(text: &str, path: &[Segment]) -> Option<usize> {
    let b = text.as_bytes();
    let mut at = skip_ws(b, 0);
    let mut best = None;
    for seg in path {
        match (seg, b.get(at)) {
            (Segment::Key(key), Some(b'{')) => {
                let mut i = skip_ws(b, at + 1);
                let mut found = None;
                while b.get(i) == Some(&b'"') {
                    let end = skip_string(b, i);
                    let value = skip_ws(b, skip_ws(b, end) + 1);
                    if &text[i + 1..end - 1] == key {
                        found = Some((i, value));
                        break;
                    }
                    i = skip_ws(b, skip_value(b, value));
                    if b.get(i) == Some(&b',') {
                        i = skip_ws(b, i + 1);
                    }
                }
                let Some((key_at, value)) = found else { return best };
                best = Some(key_at);
                at = value;
            }
            (Segment::Index(n), Some(b'[')) => {
                let mut i = skip_ws(b, at + 1);
                for _ in 0..*n {
                    i = skip_ws(b, skip_value(b, i));
                    if b.get(i) != Some(&b',') {
                        return best;
                    }
                    i = skip_ws(b, i + 1);
                }
                best = Some(i);
                at = i;
            }
            _ => break,
        }
    }
    best
}

fn skip_ws(b: &[u8], mut i: usize) -> usize {
    while b.get(i).is_some_and(u8::is_ascii_whitespace) {
        i += 1;
    }
    i
}

/// Index after the closing quote of the string that starts at `b[i] == '"'`.
fn skip_string(b: &[u8], mut i: usize) -> usize {
    i += 1;
    while i < b.len() && b[i] != b'"' {
        i += if b[i] == b'\\' { 2 } else { 1 };
    }
    i + 1
}

/// Index after the JSON value that starts at `i`.
fn skip_value(b: &[u8], i: usize) -> usize {
    match b.get(i) {
        Some(b'"') => skip_string(b, i),
        Some(b'{' | b'[') => {
            let (mut depth, mut j) = (0usize, i);
            while j < b.len() {
                match b[j] {
                    b'"' => {
                        j = skip_string(b, j);
                        continue;
                    }
                    b'{' | b'[' => depth += 1,
                    b'}' | b']' => {
                        depth -= 1;
                        if depth == 0 {
                            return j + 1;
                        }
                    }
                    _ => {}
                }
                j += 1;
            }
            j
        }
        _ => {
            let mut j = i;
            while j < b.len() && !matches!(b[j], b',' | b'}' | b']') && !b[j].is_ascii_whitespace() {
                j += 1;
            }
            j
        }
    }
}

/// True when one key path is the other or lies inside it (`phase[1]` and `phase[1].name`,
/// not `phase[10]`).
fn related(a: &str, b: &str) -> bool {
    let inside = |long: &str, short: &str| {
        long.strip_prefix(short).is_some_and(|rest| rest.is_empty() || rest.starts_with('.') || rest.starts_with('['))
    };
    inside(a, b) || inside(b, a)
}

fn line_of(text: &str, offset: usize) -> usize {
    text[..offset.min(text.len())].bytes().filter(|&b| b == b'\n').count() + 1
}

/// A `key.path=value` override, as `sphrs run --set` takes it. The value is read as a TOML
/// value (`0.02`, `[0, -9.81, 0]`, `"water"`, `true`); anything that is not valid TOML is
/// taken as a string, so `--set simulation.kernel=cubic` works.
#[derive(Clone, Debug, PartialEq)]
pub struct Override {
    /// Where the value goes.
    pub path: Vec<Segment>,
    /// The new value.
    pub value: Value,
    /// The override as written, for error messages.
    pub raw: String,
}

impl FromStr for Override {
    type Err = String;
    fn from_str(raw: &str) -> Result<Self, String> {
        let (key, value) = raw
            .split_once('=')
            .ok_or_else(|| format!("`{raw}`: expected key.path=value, e.g. simulation.particle_spacing=0.02"))?;
        let mut path = Vec::new();
        for part in key.trim().split('.') {
            let (name, indices) = match part.find('[') {
                Some(p) => (&part[..p], &part[p..]),
                None => (part, ""),
            };
            if let Ok(i) = name.parse::<usize>() {
                path.push(Segment::Index(i));
            } else if name.is_empty() {
                return Err(format!("`{raw}`: empty key in `{key}`"));
            } else {
                path.push(Segment::Key(name.to_owned()));
            }
            for idx in indices.split('[').skip(1) {
                let i = idx
                    .strip_suffix(']')
                    .and_then(|n| n.parse::<usize>().ok())
                    .ok_or_else(|| format!("`{raw}`: bad index `[{idx}` in `{key}`: expected e.g. phase[0]"))?;
                path.push(Segment::Index(i));
            }
        }
        let text = value.trim();
        let parsed = toml::from_str::<toml::Table>(&format!("v = {text}")).ok().and_then(|t| t.get("v").cloned());
        let mut found = Vec::new();
        if let Some(v) = &parsed {
            non_finite(v, &mut Vec::new(), &mut found);
        }
        if let Some((_, x)) = found.first() {
            return Err(format!("`{raw}`: {}", not_finite(*x)));
        }
        let value = parsed.and_then(|v| serde_json::to_value(v).ok()).unwrap_or_else(|| Value::String(text.to_owned()));
        Ok(Self { path, value, raw: raw.to_owned() })
    }
}

impl Override {
    /// Writes the value into a generic document, creating missing tables.
    pub fn apply(&self, doc: &mut Value) -> Result<(), SceneError> {
        let err = |msg: String| SceneError::single(format!("--set {}", self.raw), display_path(&self.path), None, msg);
        let mut node = doc;
        for (depth, seg) in self.path.iter().enumerate() {
            let last = depth + 1 == self.path.len();
            node = match seg {
                Segment::Key(k) => {
                    if !node.is_object() {
                        return Err(err(format!("`{}` is not a table", display_path(&self.path[..depth]))));
                    }
                    let map = node.as_object_mut().expect("checked object");
                    if last {
                        map.insert(k.clone(), self.value.clone());
                        return Ok(());
                    }
                    map.entry(k.clone()).or_insert_with(|| Value::Object(Default::default()))
                }
                Segment::Index(i) => {
                    let Some(items) = node.as_array_mut() else {
                        return Err(err(format!("`{}` is not an array", display_path(&self.path[..depth]))));
                    };
                    let len = items.len();
                    let Some(item) = items.get_mut(*i) else {
                        return Err(err(format!(
                            "index {i} is out of range: `{}` has {len} entries",
                            display_path(&self.path[..depth])
                        )));
                    };
                    if last {
                        *item = self.value.clone();
                        return Ok(());
                    }
                    item
                }
            };
        }
        Err(err("empty key".into()))
    }
}

/// Every NaN or ±∞ in a TOML value, with its path below `path`.
fn non_finite(value: &toml::Value, path: &mut Vec<Segment>, found: &mut Vec<(Vec<Segment>, f64)>) {
    match value {
        toml::Value::Float(x) if !x.is_finite() => found.push((path.clone(), *x)),
        toml::Value::Array(items) => {
            for (i, v) in items.iter().enumerate() {
                path.push(Segment::Index(i));
                non_finite(v, path, found);
                path.pop();
            }
        }
        toml::Value::Table(table) => {
            for (k, v) in table {
                path.push(Segment::Key(k.clone()));
                non_finite(v, path, found);
                path.pop();
            }
        }
        _ => {}
    }
}

fn not_finite(x: f64) -> String {
    format!("must be a finite number, got {x} (no value in a scene may be NaN or infinite)")
}

//! VTK XML PolyData export (`.vtp` per frame) and the ParaView `.pvd` series index.
//!
//! Each frame is one `.vtp` file holding the particles as points with one vertex cell
//! each, so ParaView renders them without a Glyph filter, and the per-particle values as
//! point data (`velocity`, `density`, `pressure`, `id`, `phase`, `kind`, `surface`,
//! `film`). Array payloads go in one raw appended block after the XML, each preceded by a
//! UInt64 byte count: no base64 or compression, so writing is a straight copy and files
//! stay seekable.
//!
//! The `.pvd` collection lists (time, file) pairs so ParaView plays the frames as one
//! time series; [`PvdWriter`] rewrites it atomically after every frame so a run that is
//! interrupted, or watched live, always leaves a loadable series.

use std::fs::{self, File};
use std::io::{self, BufWriter, Write};
use std::path::{Path, PathBuf};

use super::Snapshot;

/// The payload of one appended array, borrowed from the snapshot where possible.
enum Payload<'a> {
    F32x3(&'a [[f32; 3]]),
    F32(&'a [f32]),
    U32(&'a [u32]),
    U8(&'a [u8]),
    /// `start, start + 1, ..` as Int64: vertex connectivity and offsets, generated on
    /// the fly rather than materialised.
    Int64Seq {
        start: i64,
        len: usize,
    },
}

impl Payload<'_> {
    fn vtk_type(&self) -> &'static str {
        match self {
            Payload::F32x3(_) | Payload::F32(_) => "Float32",
            Payload::U32(_) => "UInt32",
            Payload::U8(_) => "UInt8",
            Payload::Int64Seq { .. } => "Int64",
        }
    }

    fn components(&self) -> usize {
        match self {
            Payload::F32x3(_) => 3,
            _ => 1,
        }
    }

    fn byte_len(&self) -> usize {
        match self {
            Payload::F32x3(v) => v.len() * 12,
            Payload::F32(v) => v.len() * 4,
            Payload::U32(v) => v.len() * 4,
            Payload::U8(v) => v.len(),
            Payload::Int64Seq { len, .. } => len * 8,
        }
    }

    /// Writes the UInt64 byte-count header and then the little-endian values.
    fn write<W: Write>(&self, w: &mut W) -> io::Result<()> {
        w.write_all(&(self.byte_len() as u64).to_le_bytes())?;
        match self {
            Payload::F32x3(v) => {
                for c in v.iter().flatten() {
                    w.write_all(&c.to_le_bytes())?;
                }
            }
            Payload::F32(v) => {
                for c in *v {
                    w.write_all(&c.to_le_bytes())?;
                }
            }
            Payload::U32(v) => {
                for c in *v {
                    w.write_all(&c.to_le_bytes())?;
                }
            }
            Payload::U8(v) => w.write_all(v)?,
            Payload::Int64Seq { start, len } => {
                for i in 0..*len as i64 {
                    w.write_all(&(start + i).to_le_bytes())?;
                }
            }
        }
        Ok(())
    }
}

/// A named array and the XML element it belongs in.
struct Array<'a> {
    section: &'static str,
    name: &'static str,
    payload: Payload<'a>,
}

/// Every array of a frame, in both XML order and appended-block order.
fn arrays(snap: &Snapshot, n: usize) -> [Array<'_>; 11] {
    let a = |section, name, payload| Array { section, name, payload };
    [
        a("PointData", "velocity", Payload::F32x3(&snap.velocity)),
        a("PointData", "density", Payload::F32(&snap.density)),
        a("PointData", "pressure", Payload::F32(&snap.pressure)),
        a("PointData", "id", Payload::U32(&snap.id)),
        a("PointData", "phase", Payload::U32(&snap.phase)),
        a("PointData", "kind", Payload::U8(&snap.kind)),
        a("PointData", "surface", Payload::U8(&snap.surface)),
        a("PointData", "film", Payload::F32(&snap.film)),
        a("Points", "Points", Payload::F32x3(&snap.position)),
        // One single-point vertex cell per particle.
        a("Verts", "connectivity", Payload::Int64Seq { start: 0, len: n }),
        a("Verts", "offsets", Payload::Int64Seq { start: 1, len: n }),
    ]
}

/// Writes `snap` to `path` as a VTK XML PolyData file with raw appended data.
///
/// Fails with [`io::ErrorKind::InvalidInput`], before creating the file, when the
/// snapshot's arrays do not all have the same length.
pub fn write_vtp(path: &Path, snap: &Snapshot) -> io::Result<()> {
    snap.checked_len()?;
    let mut w = BufWriter::new(File::create(path)?);
    write_vtp_to(&mut w, snap)?;
    // An explicit flush, because dropping a BufWriter swallows the final write's error.
    w.flush()
}

/// Encodes `snap` as the bytes [`write_vtp`] would write.
///
/// # Panics
///
/// When the snapshot's arrays do not all have the same length.
pub fn encode_vtp(snap: &Snapshot) -> Vec<u8> {
    let mut out = Vec::new();
    if let Err(e) = write_vtp_to(&mut out, snap) {
        // Writing into a Vec cannot fail, so this is always the length check.
        panic!("encode_vtp: {e}");
    }
    out
}

fn write_vtp_to<W: Write>(w: &mut W, snap: &Snapshot) -> io::Result<()> {
    let n = snap.checked_len()?;
    let arrays = arrays(snap, n);
    writeln!(w, "<?xml version=\"1.0\"?>")?;
    writeln!(
        w,
        "<VTKFile type=\"PolyData\" version=\"1.0\" byte_order=\"LittleEndian\" \
         header_type=\"UInt64\">"
    )?;
    writeln!(w, "  <PolyData>")?;
    writeln!(
        w,
        "    <Piece NumberOfPoints=\"{n}\" NumberOfVerts=\"{n}\" NumberOfLines=\"0\" \
         NumberOfStrips=\"0\" NumberOfPolys=\"0\">"
    )?;
    let mut open: Option<&str> = None;
    // Blocks are appended in XML order and every size follows from n, so each offset is
    // known before any data is written and the file comes out in one pass.
    let mut off = 0;
    for a in &arrays {
        if open != Some(a.section) {
            if let Some(s) = open {
                writeln!(w, "      </{s}>")?;
            }
            if a.section == "PointData" {
                // Marks the default arrays ParaView colours and glyphs by.
                writeln!(w, "      <PointData Scalars=\"density\" Vectors=\"velocity\">")?;
            } else {
                writeln!(w, "      <{}>", a.section)?;
            }
            open = Some(a.section);
        }
        writeln!(
            w,
            "        <DataArray type=\"{}\" Name=\"{}\" NumberOfComponents=\"{}\" \
             format=\"appended\" offset=\"{off}\"/>",
            a.payload.vtk_type(),
            a.name,
            a.payload.components()
        )?;
        off += 8 + a.payload.byte_len();
    }
    if let Some(s) = open {
        writeln!(w, "      </{s}>")?;
    }
    writeln!(w, "    </Piece>")?;
    writeln!(w, "  </PolyData>")?;
    write!(w, "  <AppendedData encoding=\"raw\">\n   _")?;
    for a in &arrays {
        a.payload.write(w)?;
    }
    write!(w, "\n  </AppendedData>\n</VTKFile>\n")?;
    Ok(())
}

/// Accumulates the frames of a run and writes them as a ParaView `.pvd` collection.
///
/// Call [`push`](Self::push) after writing each frame's `.vtp`, then
/// [`write`](Self::write) to refresh the index.
#[derive(Clone, Debug, Default)]
pub struct PvdWriter {
    entries: Vec<(f64, String)>,
}

impl PvdWriter {
    /// An empty collection.
    pub fn new() -> Self {
        Self::default()
    }

    /// Adds a frame at simulated `time` (s); `file` is relative to the `.pvd`'s
    /// directory, e.g. `frames/frame_00000.vtp`.
    pub fn push(&mut self, time: f64, file: impl Into<String>) {
        self.entries.push((time, file.into()));
    }

    /// The frames pushed so far, as (time, relative file name).
    pub fn entries(&self) -> &[(f64, String)] {
        &self.entries
    }

    /// The collection XML.
    fn encode(&self) -> String {
        let mut s = String::with_capacity(160 + self.entries.len() * 96);
        s.push_str("<?xml version=\"1.0\"?>\n");
        s.push_str("<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n");
        s.push_str("  <Collection>\n");
        for (time, file) in &self.entries {
            s.push_str(&format!(
                "    <DataSet timestep=\"{time}\" group=\"\" part=\"0\" file=\"{}\"/>\n",
                xml_escape(file)
            ));
        }
        s.push_str("  </Collection>\n</VTKFile>\n");
        s
    }

    /// Writes the collection to `path`, replacing any previous version atomically.
    ///
    /// The XML goes to a hidden temporary file in the same directory, which is then
    /// renamed over `path`: a reader (ParaView reloading mid-run) or a crash sees either
    /// the old or the new index, never a partial one. The cost is one small file write
    /// per call. Fails with [`io::ErrorKind::InvalidInput`] for a non-finite time.
    pub fn write(&self, path: &Path) -> io::Result<()> {
        if let Some((t, f)) = self.entries.iter().find(|(t, _)| !t.is_finite()) {
            return Err(io::Error::new(
                io::ErrorKind::InvalidInput,
                format!("pvd entry {f:?} has non-finite time {t}"),
            ));
        }
        let tmp = temp_sibling(path)?;
        // No fsync: the rename already gives readers atomicity, and syncing every frame
        // would make this the slowest part of export for no gain in a simulation cache.
        if let Err(e) = fs::write(&tmp, self.encode()).and_then(|()| fs::rename(&tmp, path)) {
            let _ = fs::remove_file(&tmp);
            return Err(e);
        }
        Ok(())
    }
}

/// `.<name>.tmp` next to `path`: the same directory keeps the rename on one filesystem,
/// which is what makes it atomic.
fn temp_sibling(path: &Path) -> io::Result<PathBuf> {
    let name = path.file_name().ok_or_else(|| {
        io::Error::new(io::ErrorKind::InvalidInput, format!("pvd path {} has no file name", path.display()))
    })?;
    Ok(path.with_file_name(format!(".{}.tmp", name.to_string_lossy())))
}

/// Escapes the characters that would end or break a double-quoted XML attribute.
fn xml_escape(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&apos;"),
            c => out.push(c),
        }
    }
    out
}

fn xml_unescape(s: &str) -> String {
    s.replace("&lt;", "<").replace("&gt;", ">").replace("&quot;", "\"").replace("&apos;", "'").replace("&amp;", "&")
}

/// One XML tag found by the scanner.
struct Tag<'a> {
    name: &'a str,
    closing: bool,
    self_closing: bool,
    attrs: Vec<(&'a str, String)>,
}

impl Tag<'_> {
    fn attr(&self, key: &str) -> Option<&str> {
        self.attrs.iter().find(|(k, _)| *k == key).map(|(_, v)| v.as_str())
    }
}

/// Splits `key="value"` pairs; single or double quotes.
fn parse_attrs(mut s: &str) -> Result<Vec<(&str, String)>, String> {
    let mut out = Vec::new();
    loop {
        s = s.trim_start();
        if s.is_empty() {
            return Ok(out);
        }
        let eq = s.find('=').ok_or_else(|| format!("attribute without value near \"{s}\""))?;
        let key = s[..eq].trim();
        let rest = s[eq + 1..].trim_start();
        let quote = rest
            .chars()
            .next()
            .filter(|&q| q == '"' || q == '\'')
            .ok_or_else(|| format!("unquoted value for attribute \"{key}\""))?;
        let end = rest[1..].find(quote).ok_or_else(|| format!("unterminated value for attribute \"{key}\""))?;
        out.push((key, xml_unescape(&rest[1..1 + end])));
        s = &rest[end + 2..];
    }
}

/// Scans the tags of an XML fragment, skipping the declaration, comments and text.
fn scan_tags(xml: &str) -> Result<Vec<Tag<'_>>, String> {
    let mut tags = Vec::new();
    let mut i = 0;
    while let Some(lt) = xml[i..].find('<').map(|p| p + i) {
        let rest = &xml[lt..];
        let skip_to = |end: &str| {
            rest.find(end).map(|p| lt + p + end.len()).ok_or_else(|| format!("unterminated markup at byte {lt}"))
        };
        if rest.starts_with("<?") {
            i = skip_to("?>")?;
            continue;
        }
        if rest.starts_with("<!--") {
            i = skip_to("-->")?;
            continue;
        }
        // '>' may legally appear inside a quoted attribute value, so track quotes.
        let mut quote = None;
        let mut gt = None;
        for (p, c) in rest.char_indices().skip(1) {
            match (quote, c) {
                (None, '"' | '\'') => quote = Some(c),
                (Some(q), c) if c == q => quote = None,
                (None, '>') => {
                    gt = Some(p);
                    break;
                }
                _ => {}
            }
        }
        let gt = gt.ok_or_else(|| format!("unterminated tag at byte {lt}"))?;
        let mut inner = &rest[1..gt];
        i = lt + gt + 1;
        if inner.starts_with('!') {
            continue;
        }
        let closing = inner.starts_with('/');
        if closing {
            inner = &inner[1..];
        }
        let self_closing = inner.ends_with('/');
        if self_closing {
            inner = &inner[..inner.len() - 1];
        }
        let name_end = inner.find(|c: char| c.is_whitespace()).unwrap_or(inner.len());
        tags.push(Tag { name: &inner[..name_end], closing, self_closing, attrs: parse_attrs(&inner[name_end..])? });
    }
    Ok(tags)
}

/// One decoded DataArray.
struct Decoded {
    /// Enclosing element: `PointData`, `Points`, `Verts`, ...
    section: String,
    name: String,
    components: usize,
    values: Vec<f64>,
}

/// Decodes every appended DataArray of a `.vtp` file as written by [`write_vtp`].
fn read_vtp_arrays(bytes: &[u8]) -> Result<(usize, Vec<Decoded>), String> {
    const MARKER: &[u8] = b"<AppendedData";
    // The XML part ends at the AppendedData tag; the first match is the real tag because
    // binary data only starts after it.
    let at = bytes
        .windows(MARKER.len())
        .position(|w| w == MARKER)
        .ok_or("no <AppendedData> element (only appended raw files are read)")?;
    let gt = bytes[at..].iter().position(|&b| b == b'>').map(|p| at + p).ok_or("unterminated <AppendedData> tag")?;
    let xml = std::str::from_utf8(&bytes[..=gt]).map_err(|_| "XML header is not UTF-8")?;
    let mut data_start = gt + 1;
    while bytes.get(data_start).is_some_and(|b| b.is_ascii_whitespace()) {
        data_start += 1;
    }
    if bytes.get(data_start) != Some(&b'_') {
        return Err("appended data does not start with '_'".into());
    }
    let data = &bytes[data_start + 1..];

    let mut stack: Vec<&str> = Vec::new();
    let mut n_points = None;
    // (array, type, offset); decoded only once the whole header has been validated.
    let mut decls: Vec<(Decoded, String, usize)> = Vec::new();
    for tag in scan_tags(xml)? {
        if tag.closing {
            match stack.pop() {
                Some(open) if open == tag.name => {}
                other => {
                    return Err(format!("</{}> closes <{}>", tag.name, other.unwrap_or("nothing")));
                }
            }
            continue;
        }
        match tag.name {
            "VTKFile" => {
                let want = [("type", "PolyData"), ("byte_order", "LittleEndian"), ("header_type", "UInt64")];
                for (k, v) in want {
                    if tag.attr(k) != Some(v) {
                        return Err(format!("VTKFile {k} is {:?}; only {v} is read", tag.attr(k)));
                    }
                }
                if tag.attr("compressor").is_some() {
                    return Err("compressed VTK files are not read".into());
                }
            }
            "Piece" => {
                if n_points.is_some() {
                    return Err("only single-Piece files are read".into());
                }
                let n = tag
                    .attr("NumberOfPoints")
                    .and_then(|v| v.parse::<usize>().ok())
                    .ok_or("Piece has no valid NumberOfPoints")?;
                n_points = Some(n);
            }
            "AppendedData" if tag.attr("encoding") != Some("raw") => {
                return Err("only encoding=\"raw\" appended data is read".into());
            }
            "DataArray" => {
                let name = tag.attr("Name").unwrap_or("").to_string();
                if tag.attr("format") != Some("appended") {
                    return Err(format!("DataArray \"{name}\" is not format=\"appended\""));
                }
                let components = match tag.attr("NumberOfComponents") {
                    None => 1,
                    Some(c) => c
                        .parse::<usize>()
                        .ok()
                        .filter(|&c| c > 0)
                        .ok_or_else(|| format!("DataArray \"{name}\": bad NumberOfComponents"))?,
                };
                let offset = tag
                    .attr("offset")
                    .and_then(|o| o.parse::<usize>().ok())
                    .ok_or_else(|| format!("DataArray \"{name}\": missing or bad offset"))?;
                let array = Decoded {
                    section: stack.last().copied().unwrap_or("").to_string(),
                    name,
                    components,
                    values: Vec::new(),
                };
                decls.push((array, tag.attr("type").unwrap_or("").to_string(), offset));
            }
            _ => {}
        }
        // The scan stops at <AppendedData>, so its closing tag is never seen.
        if !tag.self_closing && tag.name != "AppendedData" {
            stack.push(tag.name);
        }
    }
    let n = n_points.ok_or("no <Piece> element")?;
    let mut arrays = Vec::with_capacity(decls.len());
    for (mut d, ty, offset) in decls {
        decode_into(data, offset, &ty, &mut d)?;
        let per_point = d.section == "Points" || d.section == "PointData";
        if per_point && d.values.len() != n * d.components {
            return Err(format!("array \"{}\" has {} values, expected {n} x {}", d.name, d.values.len(), d.components));
        }
        arrays.push(d);
    }
    Ok((n, arrays))
}

/// Reads the appended block at `offset` (UInt64 byte count, then values) into `d`.
fn decode_into(data: &[u8], offset: usize, ty: &str, d: &mut Decoded) -> Result<(), String> {
    let name = &d.name;
    let header = data
        .get(offset..offset.saturating_add(8))
        .ok_or_else(|| format!("array \"{name}\": offset {offset} is past the data"))?;
    let count = u64::from_le_bytes(header.try_into().expect("8 bytes"));
    let count = usize::try_from(count).map_err(|_| format!("array \"{name}\": huge size"))?;
    let start = offset + 8;
    let payload = data
        .get(start..start.saturating_add(count))
        .ok_or_else(|| format!("array \"{name}\": {count} bytes run past the data"))?;
    fn conv<const K: usize>(p: &[u8], f: impl Fn([u8; K]) -> f64) -> Vec<f64> {
        p.chunks_exact(K).map(|c| f(c.try_into().expect("chunk of K"))).collect()
    }
    let size = match ty {
        "Int8" | "UInt8" => 1,
        "Int16" | "UInt16" => 2,
        "Int32" | "UInt32" | "Float32" => 4,
        "Int64" | "UInt64" | "Float64" => 8,
        _ => return Err(format!("array \"{name}\": unsupported type \"{ty}\"")),
    };
    if count % (size * d.components) != 0 {
        return Err(format!("array \"{name}\": {count} bytes is not a whole number of {ty} x {} tuples", d.components));
    }
    d.values = match ty {
        "Int8" => conv(payload, |b: [u8; 1]| f64::from(i8::from_le_bytes(b))),
        "UInt8" => conv(payload, |b: [u8; 1]| f64::from(b[0])),
        "Int16" => conv(payload, |b| f64::from(i16::from_le_bytes(b))),
        "UInt16" => conv(payload, |b| f64::from(u16::from_le_bytes(b))),
        "Int32" => conv(payload, |b| f64::from(i32::from_le_bytes(b))),
        "UInt32" => conv(payload, |b| f64::from(u32::from_le_bytes(b))),
        "Float32" => conv(payload, |b| f64::from(f32::from_le_bytes(b))),
        // Int64 beyond 2^53 loses precision; point counts never get there.
        "Int64" => conv(payload, |b| i64::from_le_bytes(b) as f64),
        "UInt64" => conv(payload, |b| u64::from_le_bytes(b) as f64),
        _ => conv(payload, f64::from_le_bytes),
    };
    Ok(())
}

/// Parses a `.vtp` file of the kind [`write_vtp`] produces (single Piece, raw appended
/// data, UInt64 headers, little-endian) into its points and point-data arrays.
///
/// Returns the points and, for each `PointData` array in file order, its name, number
/// of components and values (interleaved by component, widened to f64). Cell arrays
/// (`Verts`) are checked for consistency but not returned.
#[allow(clippy::type_complexity)]
pub fn read_vtp_points(bytes: &[u8]) -> Result<(Vec<[f32; 3]>, Vec<(String, usize, Vec<f64>)>), String> {
    let (_, arrays) = read_vtp_arrays(bytes)?;
    let mut points = None;
    let mut point_data = Vec::new();
    for a in arrays {
        match a.section.as_str() {
            "Points" => {
                if points.is_some() {
                    return Err("more than one Points array".into());
                }
                if a.components != 3 {
                    return Err(format!("Points has {} components, not 3", a.components));
                }
                // Exact for the Float32 points this writer produces.
                let p: Vec<[f32; 3]> =
                    a.values.chunks_exact(3).map(|c| [c[0] as f32, c[1] as f32, c[2] as f32]).collect();
                points = Some(p);
            }
            "PointData" => point_data.push((a.name, a.components, a.values)),
            _ => {}
        }
    }
    Ok((points.ok_or("no Points array")?, point_data))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample() -> Snapshot {
        crate::io::test_snapshot(0.375)
    }

    fn temp_dir(tag: &str) -> PathBuf {
        let dir = std::env::temp_dir().join(format!("sphrs-vtk-{tag}-{}", std::process::id()));
        fs::create_dir_all(&dir).unwrap();
        dir
    }

    /// Index of the `_` that starts the appended data (not the one in `byte_order`).
    fn data_marker(bytes: &[u8]) -> usize {
        let tag = b"<AppendedData encoding=\"raw\">";
        let at = bytes.windows(tag.len()).position(|w| w == tag).unwrap() + tag.len();
        at + bytes[at..].iter().position(|&b| b == b'_').unwrap()
    }

    /// Checks `bytes` decode back to exactly `snap`'s points and arrays.
    fn assert_round_trip(snap: &Snapshot, bytes: &[u8]) {
        let (points, arrays) = read_vtp_points(bytes).expect("read back");
        assert_eq!(points, snap.position);
        let flat3 = |v: &[[f32; 3]]| -> Vec<f64> { v.iter().flatten().map(|&c| c.into()).collect() };
        let f = |v: &[f32]| -> Vec<f64> { v.iter().map(|&c| c.into()).collect() };
        let u = |v: &[u32]| -> Vec<f64> { v.iter().map(|&c| c.into()).collect() };
        let expected = vec![
            ("velocity".to_string(), 3, flat3(&snap.velocity)),
            ("density".to_string(), 1, f(&snap.density)),
            ("pressure".to_string(), 1, f(&snap.pressure)),
            ("id".to_string(), 1, u(&snap.id)),
            ("phase".to_string(), 1, u(&snap.phase)),
            ("kind".to_string(), 1, snap.kind.iter().map(|&k| k.into()).collect()),
            ("surface".to_string(), 1, snap.surface.iter().map(|&s| s.into()).collect()),
            ("film".to_string(), 1, f(&snap.film)),
        ];
        assert_eq!(arrays, expected);

        let n = snap.len();
        let (n_read, all) = read_vtp_arrays(bytes).unwrap();
        assert_eq!(n_read, n);
        let verts: Vec<(&str, &[f64])> =
            all.iter().filter(|a| a.section == "Verts").map(|a| (a.name.as_str(), a.values.as_slice())).collect();
        let conn: Vec<f64> = (0..n).map(|i| i as f64).collect();
        let offs: Vec<f64> = (1..=n).map(|i| i as f64).collect();
        assert_eq!(verts, [("connectivity", &conn[..]), ("offsets", &offs[..])]);
    }

    #[test]
    fn round_trip_points_and_arrays() {
        let snap = sample();
        let bytes = encode_vtp(&snap);
        assert_round_trip(&snap, &bytes);
        // The f64 comparison treats -0.0 and 0.0 as equal, so check the film bits directly.
        let (_, arrays) = read_vtp_points(&bytes).unwrap();
        let film = arrays.iter().find(|(name, _, _)| name == "film").unwrap();
        let bits: Vec<u32> = film.2.iter().map(|&v| (v as f32).to_bits()).collect();
        assert_eq!(bits, snap.film.iter().map(|v| v.to_bits()).collect::<Vec<_>>());
        // Block sizes: 11 headers, 2 x 12-byte vec3 arrays, 5 x 4-byte, 2 x 1-byte, 2 x Int64.
        let n = snap.len();
        let appended = 11 * 8 + n * (12 + 12 + 4 + 4 + 4 + 4 + 1 + 1 + 4 + 8 + 8);
        let xml_len = data_marker(&bytes);
        let tail = "\n  </AppendedData>\n</VTKFile>\n".len();
        assert_eq!(bytes.len(), xml_len + 1 + appended + tail);
        println!(
            "VTP round trip: {n} points, 8 point arrays + verts equal, {} bytes ({appended} appended)",
            bytes.len()
        );
    }

    #[test]
    fn header_declares_layout() {
        let bytes = encode_vtp(&sample());
        let xml_end = data_marker(&bytes);
        let xml = std::str::from_utf8(&bytes[..xml_end]).unwrap();
        for needle in [
            "<VTKFile type=\"PolyData\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\">",
            "<Piece NumberOfPoints=\"5\" NumberOfVerts=\"5\"",
            "<PointData Scalars=\"density\" Vectors=\"velocity\">",
            "<DataArray type=\"Float32\" Name=\"velocity\" NumberOfComponents=\"3\" format=\"appended\" offset=\"0\"/>",
            // velocity: 8 + 5 * 12 = 68.
            "<DataArray type=\"Float32\" Name=\"density\" NumberOfComponents=\"1\" format=\"appended\" offset=\"68\"/>",
            // density, pressure, id, phase: 8 + 5 * 4 = 28 each, so kind starts at 180;
            // kind: 8 + 5 * 1 = 13, so surface starts at 193, and film 13 later.
            "<DataArray type=\"UInt8\" Name=\"kind\" NumberOfComponents=\"1\" format=\"appended\" offset=\"180\"/>",
            "<DataArray type=\"UInt8\" Name=\"surface\" NumberOfComponents=\"1\" format=\"appended\" offset=\"193\"/>",
            "<DataArray type=\"Float32\" Name=\"film\" NumberOfComponents=\"1\" format=\"appended\" offset=\"206\"/>",
            // film: 8 + 5 * 4 = 28.
            "<DataArray type=\"Float32\" Name=\"Points\" NumberOfComponents=\"3\" format=\"appended\" offset=\"234\"/>",
            "<DataArray type=\"Int64\" Name=\"connectivity\"",
            "<DataArray type=\"Int64\" Name=\"offsets\"",
            "<AppendedData encoding=\"raw\">",
        ] {
            assert!(xml.contains(needle), "missing {needle}\nin\n{xml}");
        }
        // The first block's count header sits right after '_'.
        assert_eq!(&bytes[xml_end + 1..xml_end + 9], &60u64.to_le_bytes());
        println!("VTP header: {} bytes of XML declare the expected arrays and offsets", xml_end);
    }

    #[test]
    fn empty_snapshot_is_valid() {
        let snap = Snapshot::default();
        let bytes = encode_vtp(&snap);
        let text = String::from_utf8_lossy(&bytes);
        assert!(text.contains("NumberOfPoints=\"0\" NumberOfVerts=\"0\""));
        assert_round_trip(&snap, &bytes);
        println!("VTP empty snapshot: {} bytes, 11 zero-length blocks", bytes.len());
    }

    #[test]
    fn write_vtp_matches_encode() {
        let dir = temp_dir("write");
        let path = dir.join("frame_00000.vtp");
        let snap = sample();
        write_vtp(&path, &snap).expect("write");
        let on_disk = fs::read(&path).unwrap();
        assert_eq!(on_disk, encode_vtp(&snap));
        let mut bad = snap.clone();
        bad.id.push(9);
        let err = write_vtp(&dir.join("bad.vtp"), &bad).expect_err("must fail");
        assert_eq!(err.kind(), io::ErrorKind::InvalidInput);
        assert!(!dir.join("bad.vtp").exists());
        fs::remove_dir_all(&dir).unwrap();
        println!("VTP write_vtp: {} bytes on disk equal encode_vtp; bad snapshot rejected: {err}", on_disk.len());
    }

    #[test]
    fn reader_rejects_other_encodings() {
        let good = encode_vtp(&sample());
        let split = data_marker(&good);
        let xml = std::str::from_utf8(&good[..split]).unwrap();
        let cases = [
            ("header_type=\"UInt64\"", "header_type=\"UInt32\"", "header_type"),
            ("encoding=\"raw\"", "encoding=\"base64\"", "raw"),
            ("type=\"UInt8\"", "type=\"Bit\"", "unsupported type"),
            ("offset=\"0\"", "offset=\"999999\"", "past the data"),
        ];
        for (from, to, needle) in cases {
            let mut bad = xml.replacen(from, to, 1).into_bytes();
            bad.extend_from_slice(&good[split..]);
            let err = read_vtp_points(&bad).expect_err(to);
            assert!(err.contains(needle), "{to}: {err}");
        }
        assert!(read_vtp_points(b"<VTKFile/>").is_err());
        println!("VTP reader: {} unsupported variants rejected", cases.len() + 1);
    }

    #[test]
    fn pvd_with_three_entries() {
        let dir = temp_dir("pvd");
        let path = dir.join("series.pvd");
        let mut pvd = PvdWriter::new();
        let times = [0.0, 0.02, 0.04];
        for (i, t) in times.iter().enumerate() {
            pvd.push(*t, format!("frames/frame_{i:05}.vtp"));
            // Rewritten after every frame, as the exporter does.
            pvd.write(&path).expect("write pvd");
        }
        let text = fs::read_to_string(&path).unwrap();
        assert!(text.starts_with("<?xml version=\"1.0\"?>\n"));
        assert!(text.contains("<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">"));
        assert!(text.ends_with("  </Collection>\n</VTKFile>\n"));
        let lines: Vec<&str> = text.lines().filter(|l| l.contains("<DataSet")).collect();
        assert_eq!(
            lines,
            [
                "    <DataSet timestep=\"0\" group=\"\" part=\"0\" file=\"frames/frame_00000.vtp\"/>",
                "    <DataSet timestep=\"0.02\" group=\"\" part=\"0\" file=\"frames/frame_00001.vtp\"/>",
                "    <DataSet timestep=\"0.04\" group=\"\" part=\"0\" file=\"frames/frame_00002.vtp\"/>",
            ]
        );
        // Well-formed: tags balance, and every DataSet's timestep parses back.
        let tags = scan_tags(&text).unwrap();
        let mut depth = 0i32;
        for t in &tags {
            if t.closing {
                depth -= 1;
            } else if !t.self_closing {
                depth += 1;
            }
            assert!(depth >= 0);
        }
        assert_eq!(depth, 0);
        let steps: Vec<f64> =
            tags.iter().filter(|t| t.name == "DataSet").map(|t| t.attr("timestep").unwrap().parse().unwrap()).collect();
        assert_eq!(steps, times);
        // The temp file is renamed away, not left behind.
        let names: Vec<_> = fs::read_dir(&dir).unwrap().map(|e| e.unwrap().file_name()).collect();
        assert_eq!(names, ["series.pvd"]);
        fs::remove_dir_all(&dir).unwrap();
        println!("PVD: 3 DataSet entries, timesteps {steps:?}, tags balanced, no temp file left");
        print!("{text}");
    }

    #[test]
    fn pvd_edge_cases() {
        let dir = temp_dir("pvd-edge");
        let path = dir.join("empty.pvd");
        PvdWriter::new().write(&path).expect("empty collection");
        let text = fs::read_to_string(&path).unwrap();
        assert!(text.contains("<Collection>\n  </Collection>"));

        let mut pvd = PvdWriter::new();
        pvd.push(1.0, "a&b \"q\".vtp");
        pvd.write(&path).unwrap();
        let text = fs::read_to_string(&path).unwrap();
        assert!(text.contains("file=\"a&amp;b &quot;q&quot;.vtp\""));
        let tags = scan_tags(&text).unwrap();
        let ds = tags.iter().find(|t| t.name == "DataSet").unwrap();
        assert_eq!(ds.attr("file"), Some("a&b \"q\".vtp"));

        pvd.push(f64::NAN, "nan.vtp");
        let err = pvd.write(&path).expect_err("NaN time");
        assert_eq!(err.kind(), io::ErrorKind::InvalidInput);
        // The previous valid index survives the failed write.
        assert_eq!(fs::read_to_string(&path).unwrap(), text);
        fs::remove_dir_all(&dir).unwrap();
        println!("PVD edge cases: empty collection, escaped file name, NaN rejected");
    }
}

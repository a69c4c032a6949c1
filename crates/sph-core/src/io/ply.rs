//! Binary PLY export of one frame's particles.
//!
//! PLY is the hand-off format for other tools: Blender's PLY importer (a vertex-only file
//! becomes a point cloud to instance or mesh with geometry nodes), Houdini, MeshLab, and
//! surface reconstructors such as splashsurf. Those tools find the points through the
//! `x`/`y`/`z` vertex properties and carry every other property along as a named
//! per-point attribute.
//!
//! Layout: `format binary_little_endian 1.0`, one `vertex` element per particle with the
//! properties `float x, y, z, vx, vy, vz, density, pressure`, `uint id, phase`,
//! `uchar kind`, `uchar surface`, `float film`, in that order. The frame time travels in
//! a `comment sphrs time <t>` header line, so a file reads back to the same [`Snapshot`].
//!
//! `surface` (the surface detector's 0/1 flag) and `film` (a bubble film particle's film
//! fraction) were appended after `kind`; files written before that lack them, and
//! [`read_ply`] reads such files with both attributes zero. Readers that look properties
//! up by name, [`read_ply`] included, are unaffected by the extra properties.

use std::fs::File;
use std::io::{self, BufWriter, Write};
use std::path::Path;

use super::{KIND_FLUID, Snapshot};

/// Vertex properties in file order, as (PLY type, name).
const PROPERTIES: [(&str, &str); 13] = [
    ("float", "x"),
    ("float", "y"),
    ("float", "z"),
    ("float", "vx"),
    ("float", "vy"),
    ("float", "vz"),
    ("float", "density"),
    ("float", "pressure"),
    ("uint", "id"),
    ("uint", "phase"),
    ("uchar", "kind"),
    ("uchar", "surface"),
    ("float", "film"),
];

/// Bytes per vertex record: 8 floats, 2 uints, 2 uchars, 1 float.
const RECORD_SIZE: usize = 8 * 4 + 2 * 4 + 2 + 4;

/// Prefix of the header comment that carries [`Snapshot::time`].
const TIME_COMMENT: &str = "sphrs time ";

/// Writes `snap` to `path` as a binary little-endian PLY file.
///
/// Fails with [`io::ErrorKind::InvalidInput`], before creating the file, when the
/// snapshot's arrays do not all have the same length.
pub fn write_ply(path: &Path, snap: &Snapshot) -> io::Result<()> {
    snap.checked_len()?;
    let mut w = BufWriter::new(File::create(path)?);
    write_ply_to(&mut w, snap)?;
    // An explicit flush, because dropping a BufWriter swallows the final write's error.
    w.flush()
}

/// Encodes `snap` as the bytes [`write_ply`] would write.
///
/// # Panics
///
/// When the snapshot's arrays do not all have the same length.
pub fn encode_ply(snap: &Snapshot) -> Vec<u8> {
    let mut out = Vec::with_capacity(512 + snap.len() * RECORD_SIZE);
    if let Err(e) = write_ply_to(&mut out, snap) {
        // Writing into a Vec cannot fail, so this is always the length check.
        panic!("encode_ply: {e}");
    }
    out
}

/// The ASCII header for `n` vertices, `end_header` line included.
fn header(n: usize, time: f64) -> String {
    let mut h = String::from("ply\nformat binary_little_endian 1.0\n");
    // `{}` prints the shortest string that parses back to the same f64.
    h.push_str(&format!("comment {TIME_COMMENT}{time}\n"));
    h.push_str(&format!("element vertex {n}\n"));
    for (ty, name) in PROPERTIES {
        h.push_str(&format!("property {ty} {name}\n"));
    }
    h.push_str("end_header\n");
    h
}

fn write_ply_to<W: Write>(w: &mut W, snap: &Snapshot) -> io::Result<()> {
    let n = snap.checked_len()?;
    w.write_all(header(n, snap.time).as_bytes())?;
    // One write per particle rather than per value keeps the BufWriter overhead low.
    let mut rec = [0u8; RECORD_SIZE];
    for i in 0..n {
        let mut at = 0;
        let mut put = |bytes: &[u8]| {
            rec[at..at + bytes.len()].copy_from_slice(bytes);
            at += bytes.len();
        };
        for c in snap.position[i] {
            put(&c.to_le_bytes());
        }
        for c in snap.velocity[i] {
            put(&c.to_le_bytes());
        }
        put(&snap.density[i].to_le_bytes());
        put(&snap.pressure[i].to_le_bytes());
        put(&snap.id[i].to_le_bytes());
        put(&snap.phase[i].to_le_bytes());
        put(&[snap.kind[i]]);
        put(&[snap.surface[i]]);
        put(&snap.film[i].to_le_bytes());
        w.write_all(&rec)?;
    }
    Ok(())
}

/// Scalar property types the reader understands.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Scalar {
    Float,
    Uint,
    Int,
    Uchar,
}

impl Scalar {
    /// Accepts both the classic PLY names and the sized aliases some writers use.
    fn parse(s: &str) -> Option<Self> {
        match s {
            "float" | "float32" => Some(Self::Float),
            "uint" | "uint32" => Some(Self::Uint),
            "int" | "int32" => Some(Self::Int),
            "uchar" | "uint8" => Some(Self::Uchar),
            _ => None,
        }
    }

    fn size(self) -> usize {
        match self {
            Self::Uchar => 1,
            _ => 4,
        }
    }
}

/// One value as stored in the file, before conversion to the snapshot's field type.
#[derive(Clone, Copy)]
enum Raw {
    F(f32),
    U(u32),
    I(i32),
    B(u8),
}

impl Raw {
    fn decode(ty: Scalar, b: &[u8]) -> Self {
        let four = || [b[0], b[1], b[2], b[3]];
        match ty {
            Scalar::Float => Raw::F(f32::from_le_bytes(four())),
            Scalar::Uint => Raw::U(u32::from_le_bytes(four())),
            Scalar::Int => Raw::I(i32::from_le_bytes(four())),
            Scalar::Uchar => Raw::B(b[0]),
        }
    }

    fn to_f32(self) -> f32 {
        match self {
            Raw::F(v) => v,
            Raw::U(v) => v as f32,
            Raw::I(v) => v as f32,
            Raw::B(v) => f32::from(v),
        }
    }

    /// `None` when the value does not fit; float sources are rejected at header time.
    fn to_u32(self) -> Option<u32> {
        match self {
            Raw::U(v) => Some(v),
            Raw::I(v) => u32::try_from(v).ok(),
            Raw::B(v) => Some(u32::from(v)),
            Raw::F(_) => None,
        }
    }
}

/// A vertex property: where it sits in a record and how it is stored.
struct Prop {
    name: String,
    ty: Scalar,
    offset: usize,
}

/// What the header says about the vertex data.
struct Header {
    time: Option<f64>,
    count: usize,
    props: Vec<Prop>,
    stride: usize,
    body_start: usize,
}

fn parse_header(bytes: &[u8]) -> Result<Header, String> {
    struct Element {
        name: String,
        count: usize,
    }
    let mut elements: Vec<Element> = Vec::new();
    let mut props: Vec<Prop> = Vec::new();
    let mut stride = 0;
    let mut time = None;
    let mut saw_format = false;
    let mut pos = 0;
    let mut line_no = 0;
    let body_start = loop {
        let Some(nl) = bytes[pos..].iter().position(|&b| b == b'\n') else {
            return Err("PLY header has no end_header line".into());
        };
        let raw = &bytes[pos..pos + nl];
        pos += nl + 1;
        line_no += 1;
        let line = std::str::from_utf8(raw)
            .map_err(|_| format!("PLY header line {line_no} is not valid UTF-8"))?
            // Tolerate CRLF headers written on Windows.
            .trim_end_matches('\r');
        if line_no == 1 {
            if line != "ply" {
                return Err("not a PLY file (first line is not \"ply\")".into());
            }
            continue;
        }
        let mut words = line.split_whitespace();
        match words.next() {
            None => {}
            Some("end_header") => break pos,
            Some("format") => {
                let rest: Vec<&str> = words.collect();
                if rest != ["binary_little_endian", "1.0"] {
                    return Err(format!(
                        "unsupported PLY format \"{}\": only binary_little_endian 1.0 is read",
                        rest.join(" ")
                    ));
                }
                saw_format = true;
            }
            Some("comment") => {
                let text = line.trim_start()["comment".len()..].trim();
                if let Some(t) = text.strip_prefix(TIME_COMMENT) {
                    let t = t.trim();
                    time = Some(t.parse::<f64>().map_err(|_| format!("bad time in PLY comment: \"{t}\""))?);
                }
            }
            Some("obj_info") => {}
            Some("element") => {
                let (Some(name), Some(count), None) = (words.next(), words.next(), words.next()) else {
                    return Err(format!("malformed PLY element line: \"{line}\""));
                };
                let count = count.parse::<usize>().map_err(|_| format!("bad count in PLY element line: \"{line}\""))?;
                if name == "vertex" && elements.iter().any(|e| e.name == "vertex") {
                    return Err("PLY header declares element vertex twice".into());
                }
                elements.push(Element { name: name.to_string(), count });
            }
            Some("property") => {
                let Some(element) = elements.last() else {
                    return Err(format!("PLY property before any element: \"{line}\""));
                };
                // Properties of other elements only matter if those elements have data,
                // which is rejected below, so they need not be understood.
                if element.name != "vertex" {
                    continue;
                }
                let words: Vec<&str> = words.collect();
                let (ty, name) = match words.as_slice() {
                    ["list", ..] => {
                        return Err(format!(
                            "list property \"{}\" in element vertex is not supported",
                            words.last().unwrap_or(&"?")
                        ));
                    }
                    [ty, name] => (*ty, *name),
                    _ => return Err(format!("malformed PLY property line: \"{line}\"")),
                };
                let ty = Scalar::parse(ty).ok_or_else(|| {
                    format!(
                        "vertex property \"{name}\" has unsupported type \"{ty}\" \
                         (expected float, uint, int or uchar)"
                    )
                })?;
                if props.iter().any(|p| p.name == name) {
                    return Err(format!("vertex property \"{name}\" declared twice"));
                }
                props.push(Prop { name: name.to_string(), ty, offset: stride });
                stride += ty.size();
            }
            Some(other) => {
                return Err(format!("unexpected PLY header keyword \"{other}\" on line {line_no}"));
            }
        }
    };
    if !saw_format {
        return Err("PLY header has no format line".into());
    }
    let mut count = None;
    for e in &elements {
        if e.name == "vertex" {
            count = Some(e.count);
        } else if e.count > 0 {
            return Err(format!("PLY element \"{}\" has {} entries; only vertex data is read", e.name, e.count));
        }
    }
    let count = count.ok_or("PLY file has no vertex element")?;
    Ok(Header { time, count, props, stride, body_start })
}

/// The values of property `p` across all records of `body`.
fn column<'a>(body: &'a [u8], stride: usize, p: &'a Prop) -> impl Iterator<Item = Raw> + 'a {
    // stride is 0 only without properties, and then x is missing and reported instead.
    body.chunks_exact(stride.max(1)).map(move |r| Raw::decode(p.ty, &r[p.offset..]))
}

/// Parses a binary little-endian PLY file into a [`Snapshot`].
///
/// Accepts `element vertex` with any subset and order of `float`/`uint`/`int`/`uchar`
/// properties. `x`, `y`, `z` are required; the known attributes (`vx`, `vy`, `vz`,
/// `density`, `pressure`, `id`, `phase`, `kind`, `surface`, `film`) are filled in when
/// present and default otherwise (zero, `id` = index, `kind` = [`KIND_FLUID`]), so files
/// from before `surface` and `film` were added read with both zero; unknown properties
/// are skipped. `id`, `phase`, `kind` and `surface` must have an integer type, and
/// `surface` must be 0 or 1. Other elements are accepted only when empty. The time comes
/// from the `comment sphrs time` line, or 0.
pub fn read_ply(bytes: &[u8]) -> Result<Snapshot, String> {
    let h = parse_header(bytes)?;
    let body = &bytes[h.body_start..];
    let need = h.count.checked_mul(h.stride).ok_or("PLY vertex count is too large")?;
    if body.len() < need {
        return Err(format!("PLY vertex data truncated: {} vertices need {need} bytes, found {}", h.count, body.len()));
    }
    if body.len() > need {
        return Err(format!("{} unexpected bytes after the PLY vertex data", body.len() - need));
    }
    let prop = |name: &str| h.props.iter().find(|p| p.name == name);
    for name in ["id", "phase", "kind", "surface"] {
        if let Some(p) = prop(name)
            && p.ty == Scalar::Float
        {
            return Err(format!("vertex property \"{name}\" is float; an integer type is required"));
        }
    }
    let floats =
        |name: &str| -> Option<Vec<f32>> { prop(name).map(|p| column(body, h.stride, p).map(Raw::to_f32).collect()) };
    let required = |name: &str| floats(name).ok_or_else(|| format!("PLY vertex element has no \"{name}\" property"));
    let optional = |name: &str| floats(name).unwrap_or_else(|| vec![0.0; h.count]);
    let zip3 = |a: Vec<f32>, b: Vec<f32>, c: Vec<f32>| -> Vec<[f32; 3]> {
        a.into_iter().zip(b).zip(c).map(|((a, b), c)| [a, b, c]).collect()
    };
    let ints = |name: &str, max: u32| -> Result<Option<Vec<u32>>, String> {
        let Some(p) = prop(name) else { return Ok(None) };
        column(body, h.stride, p)
            .enumerate()
            .map(|(i, v)| {
                v.to_u32()
                    .filter(|&v| v <= max)
                    .ok_or_else(|| format!("vertex {i}: property \"{name}\" is out of range (0..={max})"))
            })
            .collect::<Result<Vec<u32>, String>>()
            .map(Some)
    };

    let position = zip3(required("x")?, required("y")?, required("z")?);
    let velocity = zip3(optional("vx"), optional("vy"), optional("vz"));
    let id = match ints("id", u32::MAX)? {
        Some(id) => id,
        // Snapshots are in stable-id order, so the index is the natural stand-in.
        None => (0..h.count)
            .map(|i| u32::try_from(i).map_err(|_| "too many vertices for u32 ids".to_string()))
            .collect::<Result<_, _>>()?,
    };
    let phase = ints("phase", u32::MAX)?.unwrap_or_else(|| vec![0; h.count]);
    let kind = match ints("kind", u32::from(u8::MAX))? {
        // The range check above guarantees the narrowing is lossless.
        Some(k) => k.into_iter().map(|k| k as u8).collect(),
        None => vec![KIND_FLUID; h.count],
    };
    // A flag, so anything but 0 or 1 is a broken file rather than a value to wrap or clamp.
    let surface = match ints("surface", 1)? {
        Some(s) => s.into_iter().map(|s| s as u8).collect(),
        None => vec![0; h.count],
    };
    Ok(Snapshot {
        time: h.time.unwrap_or(0.0),
        position,
        velocity,
        density: optional("density"),
        pressure: optional("pressure"),
        id,
        phase,
        kind,
        surface,
        film: optional("film"),
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::io::KIND_BOUNDARY;

    fn sample() -> Snapshot {
        crate::io::test_snapshot(0.125)
    }

    /// Builds a PLY file from header lines (without `ply`/`end_header`) and a body.
    fn ply_bytes(header_lines: &[&str], body: &[u8]) -> Vec<u8> {
        let mut out = b"ply\n".to_vec();
        for l in header_lines {
            out.extend_from_slice(l.as_bytes());
            out.push(b'\n');
        }
        out.extend_from_slice(b"end_header\n");
        out.extend_from_slice(body);
        out
    }

    #[test]
    fn round_trip_is_exact() {
        let snap = sample();
        let bytes = encode_ply(&snap);
        let back = read_ply(&bytes).expect("read back");
        assert_eq!(back, snap);
        // Bitwise check too, since == treats -0.0 and 0.0 as equal.
        let bits = |s: &Snapshot| -> Vec<u32> {
            s.position
                .iter()
                .chain(&s.velocity)
                .flatten()
                .chain(&s.density)
                .chain(&s.pressure)
                .chain(&s.film)
                .map(|v| v.to_bits())
                .collect()
        };
        assert_eq!(bits(&back), bits(&snap));
        assert_eq!(back.time.to_bits(), snap.time.to_bits());
        println!(
            "PLY round trip: {} particles, {} bytes, every field equal (time {})",
            snap.len(),
            bytes.len(),
            back.time
        );
    }

    #[test]
    fn header_text_is_exact() {
        let snap = sample();
        let bytes = encode_ply(&snap);
        let expected = "ply\n\
            format binary_little_endian 1.0\n\
            comment sphrs time 0.125\n\
            element vertex 5\n\
            property float x\n\
            property float y\n\
            property float z\n\
            property float vx\n\
            property float vy\n\
            property float vz\n\
            property float density\n\
            property float pressure\n\
            property uint id\n\
            property uint phase\n\
            property uchar kind\n\
            property uchar surface\n\
            property float film\n\
            end_header\n";
        assert!(bytes.starts_with(expected.as_bytes()), "header mismatch");
        assert_eq!(bytes.len(), expected.len() + 5 * RECORD_SIZE);
        // First record, first value: x of particle 0 right after the header.
        let body = &bytes[expected.len()..];
        assert_eq!(&body[4..8], &0.5f32.to_le_bytes());
        assert_eq!(body[RECORD_SIZE - 6], KIND_FLUID);
        // Particle 0 is a surface particle with film fraction 1; the record ends with them.
        assert_eq!(body[RECORD_SIZE - 5], 1);
        assert_eq!(&body[RECORD_SIZE - 4..RECORD_SIZE], &1.0f32.to_le_bytes());
        // Particle 2's film fraction closes the third record.
        assert_eq!(&body[3 * RECORD_SIZE - 4..3 * RECORD_SIZE], &0.333_333_34f32.to_le_bytes());
        println!("PLY header: {} bytes match exactly, {} bytes per vertex", expected.len(), RECORD_SIZE);
    }

    #[test]
    fn empty_snapshot_is_valid() {
        let snap = Snapshot { time: 2.5, ..Snapshot::default() };
        let bytes = encode_ply(&snap);
        let text = std::str::from_utf8(&bytes).expect("header-only file is ASCII");
        assert!(text.contains("element vertex 0\n"));
        assert!(text.ends_with("end_header\n"));
        assert_eq!(read_ply(&bytes).expect("read back"), snap);
        println!("PLY empty snapshot: {} bytes, header only", bytes.len());
    }

    #[test]
    fn write_ply_matches_encode() {
        let dir = std::env::temp_dir().join(format!("sphrs-ply-test-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("frame.ply");
        let snap = sample();
        write_ply(&path, &snap).expect("write");
        let on_disk = std::fs::read(&path).unwrap();
        assert_eq!(on_disk, encode_ply(&snap));
        std::fs::remove_dir_all(&dir).unwrap();
        println!("PLY write_ply: {} bytes on disk equal encode_ply", on_disk.len());
    }

    #[test]
    fn inconsistent_snapshot_is_rejected() {
        let mut snap = sample();
        snap.pressure.pop();
        let dir = std::env::temp_dir().join(format!("sphrs-ply-bad-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("bad.ply");
        let err = write_ply(&path, &snap).expect_err("must fail");
        assert_eq!(err.kind(), io::ErrorKind::InvalidInput);
        assert!(!path.exists(), "no file is created for a bad snapshot");
        std::fs::remove_dir_all(&dir).unwrap();
        println!("PLY inconsistent snapshot rejected: {err}");
    }

    #[test]
    fn file_without_surface_and_film_reads_with_zeros() {
        // The layout written before `surface` and `film` were appended: the same header
        // without their two lines, and each record without its last 5 bytes.
        let snap = sample();
        let new = encode_ply(&snap);
        let text_end = new.windows(11).position(|w| w == b"end_header\n").unwrap() + 11;
        let header = std::str::from_utf8(&new[..text_end]).unwrap();
        let old_header = header.replace("property uchar surface\n", "").replace("property float film\n", "");
        assert_eq!(old_header.len(), header.len() - "property uchar surface\nproperty float film\n".len());
        let mut old = old_header.into_bytes();
        for rec in new[text_end..].chunks_exact(RECORD_SIZE) {
            old.extend_from_slice(&rec[..RECORD_SIZE - 5]);
        }
        let back = read_ply(&old).expect("older file");
        let expected = Snapshot { surface: vec![0; snap.len()], film: vec![0.0; snap.len()], ..snap };
        assert_eq!(back, expected);
        assert!(back.film.iter().all(|f| f.to_bits() == 0), "missing film reads as +0.0");
        println!("PLY older file without surface/film: {} particles read, both attributes zero", back.len());
    }

    #[test]
    fn reader_takes_any_subset_and_order() {
        // Foreign layout: reordered, an int id, an unknown float, CRLF line ends,
        // no time comment, and an empty face element as MeshLab writes.
        let mut body = Vec::new();
        for i in 0..2u8 {
            let f = f32::from(i);
            body.extend_from_slice(&(f + 0.5).to_le_bytes()); // z
            body.push(KIND_BOUNDARY); // kind
            body.extend_from_slice(&(f + 10.0).to_le_bytes()); // x
            body.extend_from_slice(&7.0f32.to_le_bytes()); // extra, skipped
            body.extend_from_slice(&(i32::from(i) + 100).to_le_bytes()); // id
            body.extend_from_slice(&(-f).to_le_bytes()); // y
        }
        let lines = [
            "format binary_little_endian 1.0\r",
            "comment written by something else\r",
            "element vertex 2\r",
            "property float z\r",
            "property uchar kind\r",
            "property float x\r",
            "property float extra\r",
            "property int id\r",
            "property float y\r",
            "element face 0\r",
            "property list uchar int vertex_indices\r",
        ];
        let snap = read_ply(&ply_bytes(&lines, &body)).expect("foreign layout");
        assert_eq!(snap.time, 0.0);
        assert_eq!(snap.position, vec![[10.0, 0.0, 0.5], [11.0, -1.0, 1.5]]);
        assert_eq!(snap.id, vec![100, 101]);
        assert_eq!(snap.kind, vec![KIND_BOUNDARY; 2]);
        assert_eq!(snap.velocity, vec![[0.0; 3]; 2]);
        assert_eq!(snap.phase, vec![0; 2]);
        assert_eq!(snap.surface, vec![0; 2]);
        assert_eq!(snap.film, vec![0.0; 2]);
        println!("PLY reader: reordered subset with unknown property and CRLF read");
    }

    #[test]
    fn reader_errors_are_clear() {
        let xyz = ["element vertex 1", "property float x", "property float y", "property float z"];
        let with = |format: &str, extra: &[&str], body: &[u8]| {
            let mut lines = vec![format];
            lines.extend_from_slice(&xyz);
            lines.extend_from_slice(extra);
            read_ply(&ply_bytes(&lines, body)).expect_err("must fail")
        };
        let le = "format binary_little_endian 1.0";
        let cases = [
            (with("format ascii 1.0", &[], &[0; 12]), "only binary_little_endian"),
            (with("format binary_big_endian 1.0", &[], &[0; 12]), "only binary_little_endian"),
            (with(le, &["property double w"], &[0; 20]), "unsupported type \"double\""),
            (with(le, &["property list uchar int idx"], &[0; 13]), "list property"),
            (with(le, &[], &[0; 11]), "truncated"),
            (with(le, &[], &[0; 13]), "unexpected bytes"),
            (with(le, &["property float id"], &[0; 16]), "integer type is required"),
            (with(le, &["property float surface"], &[0; 16]), "integer type is required"),
            (with(le, &["element face 1"], &[0; 12]), "only vertex data"),
        ];
        for (err, needle) in &cases {
            assert!(err.contains(needle), "error {err:?} should mention {needle:?}");
        }
        // kind must fit a u8: an int kind of -1 or 256 is rejected, not wrapped.
        for bad in [-1i32, 256] {
            let mut body = vec![0u8; 16];
            body[12..].copy_from_slice(&bad.to_le_bytes());
            let err = with(le, &["property int kind"], &body);
            assert!(err.contains("out of range"), "{err}");
        }
        // surface is a 0/1 flag: 2 (uchar) or -1 (int) is rejected, 1 (int) is accepted.
        let surface = |ty: &str, value: &[u8]| {
            let line = format!("property {ty} surface");
            let mut lines = vec![le];
            lines.extend_from_slice(&xyz);
            lines.push(&line);
            let mut body = vec![0u8; 12];
            body.extend_from_slice(value);
            read_ply(&ply_bytes(&lines, &body))
        };
        for (ty, value) in [("uchar", &[2u8][..]), ("int", &(-1i32).to_le_bytes()[..])] {
            let err = surface(ty, value).expect_err("surface out of range");
            assert!(err.contains("vertex 0: property \"surface\" is out of range (0..=1)"), "{err}");
            println!("  {err}");
        }
        assert_eq!(surface("int", &1i32.to_le_bytes()).expect("int surface 1").surface, vec![1]);
        let no_x = read_ply(&ply_bytes(&[le, "element vertex 0", "property float y"], &[])).expect_err("x is required");
        assert!(no_x.contains("\"x\""), "{no_x}");
        assert!(read_ply(b"solid ascii stl").is_err());
        assert!(read_ply(b"ply\nformat binary_little_endian 1.0\n").is_err());
        println!("PLY reader: {} malformed inputs rejected with clear errors", cases.len() + 7);
        for (err, _) in &cases {
            println!("  {err}");
        }
    }
}

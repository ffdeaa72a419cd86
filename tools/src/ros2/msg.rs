//! The ROS 2 messages wivi writes and reads, their CDR encoding and their `ros2msg` schemas.
//!
//! A schema is written as `ros2 bag record -s mcap` writes it (rosbag2's
//! `docs/message_definition_encoding.md`): the type's own `.msg` text, then for each type it
//! uses, depth first in order of first use, a line of 80 `=`, `MSG: pkg/msg/Type` and that
//! type's text.

use super::cdr::{CdrReader, CdrWriter};

/// `wivi_msgs/msg/WifiScan`'s definition, shipped as `ros2/wivi_msgs/msg/WifiScan.msg`.
pub const WIFI_SCAN_MSG: &str = include_str!("../../../ros2/wivi_msgs/msg/WifiScan.msg");

/// The `.msg` text of a type wivi uses, by full name (`pkg/msg/Type`).
fn definition(name: &str) -> Option<&'static str> {
    Some(match name {
        "builtin_interfaces/msg/Time" => "int32 sec\nuint32 nanosec\n",
        "builtin_interfaces/msg/Duration" => "int32 sec\nuint32 nanosec\n",
        "std_msgs/msg/Header" => "builtin_interfaces/Time stamp\nstring frame_id\n",
        "std_msgs/msg/ColorRGBA" => "float32 r\nfloat32 g\nfloat32 b\nfloat32 a\n",
        "geometry_msgs/msg/Point" => "float64 x\nfloat64 y\nfloat64 z\n",
        "geometry_msgs/msg/Vector3" => "float64 x\nfloat64 y\nfloat64 z\n",
        "geometry_msgs/msg/Quaternion" => "float64 x 0\nfloat64 y 0\nfloat64 z 0\nfloat64 w 1\n",
        "geometry_msgs/msg/Pose" => "Point position\nQuaternion orientation\n",
        "geometry_msgs/msg/PoseStamped" => "std_msgs/Header header\nPose pose\n",
        "geometry_msgs/msg/Transform" => "Vector3 translation\nQuaternion rotation\n",
        "geometry_msgs/msg/TransformStamped" => {
            "std_msgs/Header header\nstring child_frame_id\nTransform transform\n"
        }
        "tf2_msgs/msg/TFMessage" => "geometry_msgs/TransformStamped[] transforms\n",
        "sensor_msgs/msg/CompressedImage" => {
            "std_msgs/Header header\nstring format\nuint8[] data\n"
        }
        "sensor_msgs/msg/Image" => {
            "std_msgs/Header header\nuint32 height\nuint32 width\nstring encoding\n\
             uint8 is_bigendian\nuint32 step\nuint8[] data\n"
        }
        "visualization_msgs/msg/UVCoordinate" => "float32 u\nfloat32 v\n",
        "visualization_msgs/msg/MeshFile" => "string filename\nuint8[] data\n",
        "visualization_msgs/msg/Marker" => MARKER_MSG,
        "visualization_msgs/msg/MarkerArray" => "Marker[] markers\n",
        "wivi_msgs/msg/WifiScan" => WIFI_SCAN_MSG,
        _ => return None,
    })
}

/// `visualization_msgs/msg/Marker` as ROS 2 Humble and later define it.
const MARKER_MSG: &str = "int32 ARROW=0\nint32 CUBE=1\nint32 SPHERE=2\nint32 CYLINDER=3\n\
int32 LINE_STRIP=4\nint32 LINE_LIST=5\nint32 CUBE_LIST=6\nint32 SPHERE_LIST=7\nint32 POINTS=8\n\
int32 TEXT_VIEW_FACING=9\nint32 MESH_RESOURCE=10\nint32 TRIANGLE_LIST=11\n\
int32 ADD=0\nint32 MODIFY=0\nint32 DELETE=2\nint32 DELETEALL=3\n\
std_msgs/Header header\nstring ns\nint32 id\nint32 type\nint32 action\n\
geometry_msgs/Pose pose\ngeometry_msgs/Vector3 scale\nstd_msgs/ColorRGBA color\n\
builtin_interfaces/Duration lifetime\nbool frame_locked\ngeometry_msgs/Point[] points\n\
std_msgs/ColorRGBA[] colors\nstring texture_resource\nsensor_msgs/CompressedImage texture\n\
UVCoordinate[] uv_coordinates\nstring text\nstring mesh_resource\nMeshFile mesh_file\n\
bool mesh_use_embedded_materials\n";

const PRIMITIVES: &[&str] = &[
    "bool", "byte", "char", "int8", "uint8", "int16", "uint16", "int32", "uint32", "int64",
    "uint64", "float32", "float64", "string", "wstring",
];

/// The full names of the types a `.msg` text of package `pkg` uses, in order of use.
fn field_types(pkg: &str, text: &str) -> Vec<String> {
    let mut out = Vec::new();
    for line in text.lines() {
        let line = line.split('#').next().unwrap_or("").trim();
        let Some(ty) = line.split_whitespace().next() else {
            continue;
        };
        let base = ty.split(['[', '<']).next().unwrap_or(ty);
        if PRIMITIVES.contains(&base) {
            continue;
        }
        let full = match base.split_once('/') {
            Some((p, t)) => format!("{p}/msg/{t}"),
            None => format!("{pkg}/msg/{base}"),
        };
        out.push(full);
    }
    out
}

/// The `ros2msg` schema of type `name` (`pkg/msg/Type`): its text and every dependency's.
pub fn schema(name: &str) -> String {
    let mut out = definition(name)
        .unwrap_or_else(|| panic!("no definition of {name}"))
        .to_string();
    let mut seen = vec![name.to_string()];
    let mut stack: Vec<String> = Vec::new();
    push_deps(name, &mut stack);
    while let Some(dep) = stack.pop() {
        if seen.contains(&dep) {
            continue;
        }
        out.push_str(&"=".repeat(80));
        out.push_str("\nMSG: ");
        out.push_str(&dep);
        out.push('\n');
        out.push_str(definition(&dep).unwrap_or_else(|| panic!("no definition of {dep}")));
        push_deps(&dep, &mut stack);
        seen.push(dep);
    }
    out
}

fn push_deps(name: &str, stack: &mut Vec<String>) {
    let pkg = name.split('/').next().unwrap_or("");
    let text = definition(name).unwrap_or("");
    // Reversed onto the stack, so that they come out in order of use (depth first).
    for t in field_types(pkg, text).into_iter().rev() {
        stack.push(t);
    }
}

/// A time in nanoseconds since the epoch as `builtin_interfaces/Time`.
fn time(w: &mut CdrWriter, ns: u64) {
    w.i32((ns / 1_000_000_000) as i32);
    w.u32((ns % 1_000_000_000) as u32);
}

fn read_time(r: &mut CdrReader, what: &str) -> Result<u64, String> {
    let sec = r.i32(what)?;
    let nsec = r.u32(what)?;
    if sec < 0 || nsec >= 1_000_000_000 {
        return Err(format!(
            "{what} is {sec} s {nsec} ns, before the epoch or malformed"
        ));
    }
    Ok(sec as u64 * 1_000_000_000 + nsec as u64)
}

/// `std_msgs/msg/Header`: a stamp and a frame.
#[derive(Debug, Clone, PartialEq)]
pub struct Header {
    /// Stamp, in nanoseconds since the epoch.
    pub stamp_ns: u64,
    /// Coordinate frame of the data.
    pub frame_id: String,
}

impl Header {
    fn write(&self, w: &mut CdrWriter) {
        time(w, self.stamp_ns);
        w.string(&self.frame_id);
    }

    fn read(r: &mut CdrReader) -> Result<Header, String> {
        Ok(Header {
            stamp_ns: read_time(r, "header.stamp")?,
            frame_id: r.string("header.frame_id")?,
        })
    }

    /// The message alone (`std_msgs/msg/Header` as a request).
    pub fn encode(&self) -> Vec<u8> {
        let mut w = CdrWriter::new();
        self.write(&mut w);
        w.finish()
    }
}

/// A planar pose: position in metres, heading counter-clockwise from +x in radians.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlanarPose {
    /// x, in metres.
    pub x_m: f64,
    /// y, in metres.
    pub y_m: f64,
    /// Heading, in radians.
    pub yaw_rad: f64,
}

/// Heading of a quaternion (x, y, z, w) about +z, in radians.
fn yaw_of(qx: f64, qy: f64, qz: f64, qw: f64) -> f64 {
    (2.0 * (qw * qz + qx * qy)).atan2(1.0 - 2.0 * (qy * qy + qz * qz))
}

fn write_pose(w: &mut CdrWriter, p: PlanarPose) {
    w.f64(p.x_m);
    w.f64(p.y_m);
    w.f64(0.0);
    let h = p.yaw_rad / 2.0;
    for v in [0.0, 0.0, h.sin(), h.cos()] {
        w.f64(v);
    }
}

fn read_pose(r: &mut CdrReader, what: &str) -> Result<PlanarPose, String> {
    let mut v = [0f64; 7];
    for x in &mut v {
        *x = r.f64(what)?;
    }
    Ok(PlanarPose {
        x_m: v[0],
        y_m: v[1],
        yaw_rad: yaw_of(v[3], v[4], v[5], v[6]),
    })
}

/// `geometry_msgs/msg/PoseStamped` of a planar pose (z = 0, rotation about +z).
pub fn encode_pose_stamped(h: &Header, p: PlanarPose) -> Vec<u8> {
    let mut w = CdrWriter::new();
    h.write(&mut w);
    write_pose(&mut w, p);
    w.finish()
}

/// Reads a `geometry_msgs/msg/PoseStamped` as a planar pose.
pub fn decode_pose_stamped(b: &[u8]) -> Result<(Header, PlanarPose), String> {
    let mut r = CdrReader::new(b)?;
    let h = Header::read(&mut r)?;
    Ok((h, read_pose(&mut r, "pose")?))
}

/// One transform of a `tf2_msgs/msg/TFMessage`: parent frame, child frame, planar pose.
#[derive(Debug, Clone, PartialEq)]
pub struct Transform {
    /// Header (its frame is the parent).
    pub header: Header,
    /// The child frame.
    pub child_frame_id: String,
    /// The child's pose in the parent.
    pub pose: PlanarPose,
}

/// Reads a `tf2_msgs/msg/TFMessage`.
pub fn decode_tf(b: &[u8]) -> Result<Vec<Transform>, String> {
    let mut r = CdrReader::new(b)?;
    let n = r.count(16, "transforms")?;
    let mut out = Vec::with_capacity(n);
    for _ in 0..n {
        let header = Header::read(&mut r)?;
        let child_frame_id = r.string("child_frame_id")?;
        let pose = read_pose(&mut r, "transform")?;
        out.push(Transform {
            header,
            child_frame_id,
            pose,
        });
    }
    Ok(out)
}

/// `sensor_msgs/msg/CompressedImage`.
pub fn encode_compressed_image(h: &Header, format: &str, data: &[u8]) -> Vec<u8> {
    let mut w = CdrWriter::new();
    h.write(&mut w);
    w.string(format);
    w.bytes(data);
    w.finish()
}

/// Reads a `sensor_msgs/msg/CompressedImage`: header, format, the compressed bytes.
pub fn decode_compressed_image(b: &[u8]) -> Result<(Header, String, &[u8]), String> {
    let mut r = CdrReader::new(b)?;
    let h = Header::read(&mut r)?;
    let format = r.string("format")?;
    Ok((h, format, r.bytes("data")?))
}

/// A raw `sensor_msgs/msg/Image`.
#[derive(Debug)]
pub struct RawImage<'a> {
    /// Header.
    pub header: Header,
    /// Rows.
    pub height: u32,
    /// Columns.
    pub width: u32,
    /// Pixel encoding (`rgb8`, `bgr8`, `rgba8`, `bgra8`, `mono8`).
    pub encoding: String,
    /// Bytes per row.
    pub step: u32,
    /// The pixels.
    pub data: &'a [u8],
}

/// Reads a `sensor_msgs/msg/Image`.
pub fn decode_image(b: &[u8]) -> Result<RawImage<'_>, String> {
    let mut r = CdrReader::new(b)?;
    let header = Header::read(&mut r)?;
    let height = r.u32("height")?;
    let width = r.u32("width")?;
    let encoding = r.string("encoding")?;
    let _big_endian = r.u8("is_bigendian")?;
    let step = r.u32("step")?;
    let data = r.bytes("data")?;
    Ok(RawImage {
        header,
        height,
        width,
        encoding,
        step,
        data,
    })
}

/// Encodes a raw `sensor_msgs/msg/Image` (tests and tools that write one).
pub fn encode_image(h: &Header, width: u32, height: u32, encoding: &str, data: &[u8]) -> Vec<u8> {
    let mut w = CdrWriter::new();
    h.write(&mut w);
    w.u32(height);
    w.u32(width);
    w.string(encoding);
    w.u8(0);
    w.u32((data.len() as u32).checked_div(height).unwrap_or(0));
    w.bytes(data);
    w.finish()
}

/// `wivi_msgs/msg/WifiScan`'s constant for an AP listed but not heard.
pub const WIFI_NOT_HEARD: i16 = 127;

/// `wivi_msgs/msg/WifiScan`: the BSSIDs heard and their RSSI, in dBm.
pub fn encode_wifi_scan(h: &Header, heard: &[(&str, i16)]) -> Vec<u8> {
    let mut w = CdrWriter::new();
    h.write(&mut w);
    w.u32(heard.len() as u32);
    for (b, _) in heard {
        w.string(b);
    }
    w.u32(heard.len() as u32);
    for (_, v) in heard {
        w.i16(*v);
    }
    w.finish()
}

/// Reads a `wivi_msgs/msg/WifiScan`: header and (BSSID, RSSI in dBm or [`WIFI_NOT_HEARD`]).
pub fn decode_wifi_scan(b: &[u8]) -> Result<(Header, Vec<(String, i16)>), String> {
    let mut r = CdrReader::new(b)?;
    let h = Header::read(&mut r)?;
    let n = r.count(5, "bssids")?;
    let mut bssids = Vec::with_capacity(n);
    for _ in 0..n {
        bssids.push(r.string("bssids")?);
    }
    let m = r.count(2, "rssi_dbm")?;
    if m != n {
        return Err(format!("lists {n} BSSIDs but {m} RSSI values"));
    }
    let mut out = Vec::with_capacity(n);
    for b in bssids {
        out.push((b, r.i16("rssi_dbm")?));
    }
    Ok((h, out))
}

/// A line or point marker of a `visualization_msgs/msg/MarkerArray`.
#[derive(Debug, Clone)]
pub struct Marker {
    /// Namespace.
    pub ns: String,
    /// Id within the namespace.
    pub id: i32,
    /// Marker type: 5 LINE_LIST, 7 SPHERE_LIST, 9 TEXT_VIEW_FACING.
    pub kind: i32,
    /// Pose of the marker (its points are in this frame).
    pub position: [f64; 3],
    /// Line width or sphere size, in metres.
    pub scale: [f64; 3],
    /// RGBA in 0..1.
    pub color: [f32; 4],
    /// Points, in metres.
    pub points: Vec<[f64; 3]>,
    /// Text (TEXT_VIEW_FACING).
    pub text: String,
}

/// `visualization_msgs/msg/MarkerArray` of `markers`, all with header `h`.
pub fn encode_marker_array(h: &Header, markers: &[Marker]) -> Vec<u8> {
    let mut w = CdrWriter::new();
    w.u32(markers.len() as u32);
    for m in markers {
        h.write(&mut w);
        w.string(&m.ns);
        w.i32(m.id);
        w.i32(m.kind);
        w.i32(0); // ADD
        for v in m.position {
            w.f64(v);
        }
        for v in [0.0, 0.0, 0.0, 1.0] {
            w.f64(v);
        }
        for v in m.scale {
            w.f64(v);
        }
        for v in m.color {
            w.f32(v);
        }
        time(&mut w, 0); // lifetime 0: for ever
        w.bool(false);
        w.u32(m.points.len() as u32);
        for p in &m.points {
            for v in p {
                w.f64(*v);
            }
        }
        w.u32(0); // colors: all `color`
        w.string(""); // texture_resource
        Header {
            stamp_ns: 0,
            frame_id: String::new(),
        }
        .write(&mut w);
        w.string(""); // texture.format
        w.bytes(&[]); // texture.data
        w.u32(0); // uv_coordinates
        w.string(&m.text);
        w.string(""); // mesh_resource
        w.string(""); // mesh_file.filename
        w.bytes(&[]); // mesh_file.data
        w.bool(false);
    }
    w.finish()
}

/// A photo message as (stamp, width, height, RGB8 pixels).
pub fn decode_photo(data: &[u8], raw: bool) -> Result<(u64, u32, u32, Vec<u8>), String> {
    if raw {
        let im = decode_image(data)?;
        let (w, h) = (im.width as usize, im.height as usize);
        let bpp = match im.encoding.as_str() {
            "rgb8" | "bgr8" => 3,
            "rgba8" | "bgra8" => 4,
            "mono8" => 1,
            e => {
                return Err(format!(
                    "has encoding \"{e}\"; wivi reads rgb8, bgr8, rgba8, bgra8 and mono8"
                ))
            }
        };
        let step = im.step as usize;
        if step < w * bpp || im.data.len() < step * h {
            return Err(format!(
                "holds {} bytes, too few for {w}×{h} {} (step {step})",
                im.data.len(),
                im.encoding
            ));
        }
        let mut rgb = Vec::with_capacity(w * h * 3);
        for y in 0..h {
            let row = &im.data[y * step..y * step + w * bpp];
            for px in row.chunks_exact(bpp) {
                match im.encoding.as_str() {
                    "rgb8" | "rgba8" => rgb.extend_from_slice(&px[..3]),
                    "bgr8" | "bgra8" => rgb.extend_from_slice(&[px[2], px[1], px[0]]),
                    _ => rgb.extend_from_slice(&[px[0], px[0], px[0]]),
                }
            }
        }
        return Ok((im.header.stamp_ns, im.width, im.height, rgb));
    }
    let (h, format, bytes) = decode_compressed_image(data)?;
    let img = image::load_from_memory(bytes)
        .map_err(|e| format!("cannot be decoded as \"{format}\" ({e})"))?
        .to_rgb8();
    Ok((h.stamp_ns, img.width(), img.height(), img.into_raw()))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pose_stamped_schema_lists_dependencies_depth_first() {
        let s = schema("geometry_msgs/msg/PoseStamped");
        let heads: Vec<&str> = s.lines().filter(|l| l.starts_with("MSG: ")).collect();
        assert_eq!(
            heads,
            [
                "MSG: std_msgs/msg/Header",
                "MSG: builtin_interfaces/msg/Time",
                "MSG: geometry_msgs/msg/Pose",
                "MSG: geometry_msgs/msg/Point",
                "MSG: geometry_msgs/msg/Quaternion",
            ]
        );
        assert!(s.starts_with("std_msgs/Header header\nPose pose\n========"));
        assert!(s.contains(&format!("\n{}\nMSG: ", "=".repeat(80))));
    }

    #[test]
    fn wifi_scan_round_trips_and_its_schema_has_the_header() {
        let h = Header {
            stamp_ns: 28_800_500_000_000,
            frame_id: "base_link".into(),
        };
        let b = encode_wifi_scan(
            &h,
            &[("24:de:c6:7a:3c:10", -61), ("24:de:c6:7a:3c:18", -80)],
        );
        let (h2, v) = decode_wifi_scan(&b).unwrap();
        assert_eq!(h2, h);
        assert_eq!(
            v,
            [
                ("24:de:c6:7a:3c:10".to_string(), -61),
                ("24:de:c6:7a:3c:18".into(), -80)
            ]
        );
        let s = schema("wivi_msgs/msg/WifiScan");
        assert!(s.contains("\nMSG: std_msgs/msg/Header\n"), "{s}");
    }

    #[test]
    fn planar_pose_yaw_survives_the_quaternion() {
        let h = Header {
            stamp_ns: 1,
            frame_id: "map".into(),
        };
        for yaw in [0.0, 1.0, -2.5, 3.1] {
            let p = PlanarPose {
                x_m: 1.25,
                y_m: -3.5,
                yaw_rad: yaw,
            };
            let (_, q) = decode_pose_stamped(&encode_pose_stamped(&h, p)).unwrap();
            assert_eq!((q.x_m, q.y_m), (1.25, -3.5));
            assert!((q.yaw_rad - yaw).abs() < 1e-12, "{yaw} → {}", q.yaw_rad);
        }
    }

    #[test]
    fn jpeg_and_bgr8_photos_decode_to_rgb() {
        let h = Header {
            stamp_ns: 5,
            frame_id: "camera".into(),
        };
        // A grey 16 × 8 JPEG, as image_transport's compressed images mostly are.
        let grey = vec![128u8; 16 * 8 * 3];
        let mut jpeg = Vec::new();
        image::codecs::jpeg::JpegEncoder::new(&mut jpeg)
            .encode(&grey, 16, 8, image::ExtendedColorType::Rgb8)
            .unwrap();
        let m = encode_compressed_image(&h, "rgb8; jpeg compressed bgr8", &jpeg);
        let (t, w, ht, rgb) = decode_photo(&m, false).unwrap();
        assert_eq!((t, w, ht, rgb.len()), (5, 16, 8, 16 * 8 * 3));
        assert!(rgb.iter().all(|&v| (v as i32 - 128).abs() <= 2));
        // Raw bgr8 rows with padding: blue first, swapped to RGB.
        let data = [1u8, 2, 3, 9, 4, 5, 6, 9];
        let m = encode_image(&h, 1, 2, "bgr8", &data);
        let (_, w, ht, rgb) = decode_photo(&m, true).unwrap();
        assert_eq!((w, ht), (1, 2));
        assert_eq!(rgb, [3, 2, 1, 6, 5, 4]);
        let err = decode_photo(&encode_image(&h, 1, 1, "yuv422", &[0, 0]), true).unwrap_err();
        assert!(err.contains("\"yuv422\""), "{err}");
    }
}

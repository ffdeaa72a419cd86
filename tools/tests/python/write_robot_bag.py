"""Writes a ROS 2 bag (MCAP storage) the way a robot's recorder would, with the Python
`rosbags` package alone (not wivi): a robot that drives along a corridor and stops at a few
points; at each stop it turns in place taking photos, while its WiFi node scans.

- /tf (tf2_msgs/msg/TFMessage): map → base_link at 10 Hz, while driving and stopped;
- /camera/image_raw (sensor_msgs/msg/Image, rgb8 32 × 24) or, with --jpeg-free
  --compressed, /camera/image/compressed (sensor_msgs/msg/CompressedImage, png);
- /wifi/scan (wivi_msgs/msg/WifiScan): 1 Hz, the APs heard; an AP out of range is left out,
  one fixed-list AP is listed with NOT_HEARD (127);
- /chatter (std_msgs/msg/String): a topic the import does not read.

Usage: python3 write_robot_bag.py BAG_DIR [--stops N] [--mixed-sizes] [--extra-bssid]
Prints the path of the .mcap file inside BAG_DIR and a JSON summary of what it wrote.
"""

import argparse
import json
import math
import zlib
import struct
from pathlib import Path

from rosbags.rosbag2 import StoragePlugin, Writer
from rosbags.typesys import Stores, get_typestore, get_types_from_msg

REPO = Path(__file__).resolve().parents[3]
APS = ["24:de:c6:00:00:%02x" % i for i in range(1, 7)]


def png_rgb(width, height, rgb):
    raw = b"".join(b"\x00" + rgb[y * width * 3:(y + 1) * width * 3] for y in range(height))
    def chunk(kind, data):
        c = struct.pack(">I", len(data)) + kind + data
        return c + struct.pack(">I", zlib.crc32(kind + data) & 0xFFFFFFFF)
    ihdr = struct.pack(">IIBBBBB", width, height, 8, 2, 0, 0, 0)
    return b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", ihdr) + chunk(b"IDAT", zlib.compress(raw)) + chunk(b"IEND", b"")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("bag")
    ap.add_argument("--stops", type=int, default=3)
    ap.add_argument("--photos", type=int, default=4)
    ap.add_argument("--compressed", action="store_true")
    ap.add_argument("--mixed-sizes", action="store_true")
    ap.add_argument("--extra-bssid", action="store_true")
    a = ap.parse_args()

    ts = get_typestore(Stores.ROS2_HUMBLE)
    msg_text = (REPO / "ros2/wivi_msgs/msg/WifiScan.msg").read_text()
    ts.register(get_types_from_msg(msg_text, "wivi_msgs/msg/WifiScan"))
    Header = ts.types["std_msgs/msg/Header"]
    Time = ts.types["builtin_interfaces/msg/Time"]
    TFMessage = ts.types["tf2_msgs/msg/TFMessage"]
    TransformStamped = ts.types["geometry_msgs/msg/TransformStamped"]
    Transform = ts.types["geometry_msgs/msg/Transform"]
    Vector3 = ts.types["geometry_msgs/msg/Vector3"]
    Quaternion = ts.types["geometry_msgs/msg/Quaternion"]
    Image = ts.types["sensor_msgs/msg/Image"]
    CompressedImage = ts.types["sensor_msgs/msg/CompressedImage"]
    WifiScan = ts.types["wivi_msgs/msg/WifiScan"]
    String = ts.types["std_msgs/msg/String"]
    import numpy as np

    def stamp(ns):
        return Time(sec=ns // 1_000_000_000, nanosec=ns % 1_000_000_000)

    out = Path(a.bag)
    summary = {"stops": [], "scans": 0, "photos": 0}
    with Writer(out, version=9, storage_plugin=StoragePlugin.MCAP) as w:
        tf = w.add_connection("/tf", "tf2_msgs/msg/TFMessage", typestore=ts)
        img_topic = "/camera/image/compressed" if a.compressed else "/camera/image_raw"
        img_type = "sensor_msgs/msg/CompressedImage" if a.compressed else "sensor_msgs/msg/Image"
        cam = w.add_connection(img_topic, img_type, typestore=ts)
        wifi = w.add_connection("/wifi/scan", "wivi_msgs/msg/WifiScan", typestore=ts)
        chat = w.add_connection("/chatter", "std_msgs/msg/String", typestore=ts)

        t0 = 1_700_000_000 * 1_000_000_000  # a robot's clock: Unix time
        events = []
        x, y, yaw = 0.0, 2.0, 0.0
        t = t0
        for s in range(a.stops):
            # Drive 2 m east at 0.5 m/s (4 s), poses at 10 Hz.
            for k in range(40):
                x += 0.05
                t += 100_000_000
                events.append((t, "pose", (x, y, yaw)))
                if k % 10 == 0:
                    events.append((t, "scan", (x, y)))
            stop = {"x": x, "y": y, "t0": t}
            # Stopped 8 s: turns in place; a photo every 2 s, a scan every second.
            for k in range(80):
                t += 100_000_000
                yaw = math.remainder(yaw + 2 * math.pi / 80, 2 * math.pi)
                events.append((t, "pose", (x, y, yaw)))
                if k % 10 == 5:
                    events.append((t, "scan", (x, y)))
                if k % 20 == 10 and (k // 20) < a.photos:
                    events.append((t, "photo", (s, k // 20)))
            stop["t1"] = t
            summary["stops"].append(stop)
        events.append((t + 1, "chatter", None))
        for t, kind, v in sorted(events, key=lambda e: e[0]):
            h = Header(stamp=stamp(t), frame_id="map")
            if kind == "pose":
                px, py, pyaw = v
                msg = TFMessage(transforms=[TransformStamped(
                    header=h, child_frame_id="base_link",
                    transform=Transform(translation=Vector3(x=px, y=py, z=0.0),
                                        rotation=Quaternion(x=0.0, y=0.0, z=math.sin(pyaw / 2), w=math.cos(pyaw / 2))))])
                w.write(tf, t, ts.serialize_cdr(msg, "tf2_msgs/msg/TFMessage"))
            elif kind == "scan":
                px, py = v
                bssids, rssi = [], []
                for i, b in enumerate(APS):
                    d = math.hypot(px - 3.0 * i, py)
                    level = int(round(-35 - 20 * math.log10(max(d, 1.0))))
                    if d < 9:
                        bssids.append(b)
                        rssi.append(level)
                bssids.append("24:de:c6:00:00:ff")  # a fixed-list AP, not heard
                rssi.append(127)
                if a.extra_bssid:
                    bssids.append("66:66:66:66:66:66")
                    rssi.append(-70)
                msg = WifiScan(header=Header(stamp=stamp(t), frame_id="base_link"), bssids=bssids,
                               rssi_dbm=np.array(rssi, dtype=np.int16))
                w.write(wifi, t, ts.serialize_cdr(msg, "wivi_msgs/msg/WifiScan"))
                summary["scans"] += 1
            elif kind == "photo":
                s, k = v
                width, height = (32, 24) if not (a.mixed_sizes and s == 1) else (16, 12)
                rgb = bytes(((s * 40 + k * 10 + xx + yy) % 256) for yy in range(height) for xx in range(width) for _ in range(3))
                hh = Header(stamp=stamp(t), frame_id="camera")
                if a.compressed:
                    msg = CompressedImage(header=hh, format="png", data=np.frombuffer(png_rgb(width, height, rgb), dtype=np.uint8))
                    w.write(cam, t, ts.serialize_cdr(msg, img_type))
                else:
                    msg = Image(header=hh, height=height, width=width, encoding="rgb8", is_bigendian=0,
                                step=width * 3, data=np.frombuffer(rgb, dtype=np.uint8))
                    w.write(cam, t, ts.serialize_cdr(msg, img_type))
                summary["photos"] += 1
            else:
                w.write(chat, t, ts.serialize_cdr(String(data="hello"), "std_msgs/msg/String"))
    mcap_files = sorted(out.glob("*.mcap"))
    print(json.dumps({"mcap": str(mcap_files[0]), **summary}))


if __name__ == "__main__":
    main()

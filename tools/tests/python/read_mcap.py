"""Reads an MCAP file that `wivi export mcap` wrote with the Python `mcap` and
`mcap-ros2-support` packages alone (an independent reader: it knows nothing of wivi's code),
decodes every message and prints, as JSON, what a test compares with the datasets:
per topic its schema, message count and a few decoded values.

Usage: python3 read_mcap.py FILE.mcap
"""

import json
import sys

from mcap.reader import make_reader
from mcap_ros2.decoder import DecoderFactory


def main(path):
    topics = {}
    metadata = []
    attachments = []
    with open(path, "rb") as f:
        reader = make_reader(f, decoder_factories=[DecoderFactory()])
        header = reader.get_header()
        for schema, channel, message, ros in reader.iter_decoded_messages(log_time_order=False):
            t = topics.setdefault(
                channel.topic,
                {
                    "schema": schema.name,
                    "schema_encoding": schema.encoding,
                    "message_encoding": channel.message_encoding,
                    "count": 0,
                    "first": None,
                    "stamps_match_log_time": True,
                },
            )
            t["count"] += 1
            h = getattr(ros, "header", None)
            if h is not None:
                stamp = h.stamp.sec * 1_000_000_000 + h.stamp.nanosec
                if stamp != message.log_time:
                    t["stamps_match_log_time"] = False
            if t["first"] is None:
                t["first"] = summarize(schema.name, ros, message.log_time)
            if schema.name == "wivi_msgs/msg/WifiScan":
                t.setdefault("heard", 0)
                t["heard"] += len(ros.bssids)
                assert len(ros.bssids) == len(ros.rssi_dbm)
        f.seek(0)
        reader = make_reader(f)
        for m in reader.iter_metadata():
            metadata.append({"name": m.name, "metadata": dict(m.metadata)})
        for a in reader.iter_attachments():
            attachments.append({"name": a.name, "media_type": a.media_type, "size": len(a.data)})
    print(
        json.dumps(
            {
                "profile": header.profile,
                "topics": topics,
                "metadata_names": [m["name"] for m in metadata],
                "datasets": [m["metadata"] for m in metadata if m["name"] == "wivi.dataset"],
                "attachments": attachments,
            }
        )
    )


def summarize(schema, ros, log_time):
    out = {"log_time": log_time}
    if schema == "geometry_msgs/msg/PoseStamped":
        p, q = ros.pose.position, ros.pose.orientation
        out.update(x=p.x, y=p.y, qz=q.z, qw=q.w, frame=ros.header.frame_id)
    elif schema == "sensor_msgs/msg/CompressedImage":
        data = bytes(ros.data)
        out.update(format=ros.format, png=data[:8] == b"\x89PNG\r\n\x1a\n", size=len(data),
                   width=int.from_bytes(data[16:20], "big"), height=int.from_bytes(data[20:24], "big"))
    elif schema == "wivi_msgs/msg/WifiScan":
        out.update(bssids=list(ros.bssids), rssi_dbm=list(ros.rssi_dbm))
    elif schema == "visualization_msgs/msg/MarkerArray":
        out.update(markers=[{"ns": m.ns, "type": m.type, "points": len(m.points), "text": m.text}
                            for m in ros.markers[:3]], count=len(ros.markers))
    return out


if __name__ == "__main__":
    main(sys.argv[1])

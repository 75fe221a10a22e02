#!/usr/bin/env python3
"""An independent reader of a twirl log, on the Python `mcap` package and its protobuf
decoder (pip install mcap mcap-protobuf-support).

Checks, failing with a message and exit code 1:
- every CRC: chunk CRCs and the data section CRC (the reader validates them), and the
  summary section CRC (recomputed here from the footer);
- the schema names of the channels, and the channel list;
- that every message of every channel decodes with its channel's protobuf schema;
- that log times never go back, in file order;
- that the bar's rotation about z from /bar/pose, unwrapped, matches the summary's
  rotation_deg to within --tolerance-deg (1 degree).

Usage: read_mcap.py FILE [--tolerance-deg 1.0]
Exit code 2 if the mcap or mcap-protobuf-support package is missing.
"""

import argparse
import json
import math
import struct
import sys
import zlib

try:
    from mcap.records import Channel, Footer, Message, Metadata, Schema
    from mcap.stream_reader import StreamReader
    from mcap_protobuf.decoder import DecoderFactory
except ImportError:
    print(
        "the Python mcap packages are missing: pip install mcap mcap-protobuf-support",
        file=sys.stderr,
    )
    sys.exit(2)

EXPECTED_SCHEMAS = {
    "/scene": "foxglove.SceneUpdate",
    "/tf": "foxglove.FrameTransforms",
    "/bar/pose": "foxglove.PoseInFrame",
    "/fingers/joints": "twirl.FingerJoints",
    "/fingers/force": "twirl.CommandedForce",
    "/contacts": "twirl.Contacts",
    "/gait": "twirl.Gait",
    "/servo": "twirl.ServoTiming",
}
OPTIONAL_SCHEMAS = {
    "/tendons": "twirl.Tendons",
    "/bar/estimate": "foxglove.PoseInFrame",
    "/tactile": "twirl.Tactile",
    "/gait/regrasp": "twirl.Regrasp",
}

MAGIC_LENGTH = 8
# Footer record: opcode (1), length (8), summary_start (8), summary_offset_start (8),
# summary_crc (4), then the closing magic.
FOOTER_LENGTH = 1 + 8 + 8 + 8 + 4


class CheckFailed(Exception):
    pass


def check_summary_crc(data):
    """The footer's summary CRC covers the summary section and the footer up to the CRC."""
    footer_start = len(data) - MAGIC_LENGTH - FOOTER_LENGTH
    if footer_start < MAGIC_LENGTH or data[footer_start] != 0x02:
        raise CheckFailed("no footer record before the closing magic")
    summary_start, _offsets, crc = struct.unpack_from("<QQI", data, footer_start + 9)
    if summary_start == 0 or crc == 0:
        raise CheckFailed("the file has no summary section CRC")
    computed = zlib.crc32(data[summary_start : footer_start + 9 + 16])
    if computed != crc:
        raise CheckFailed(f"summary CRC {computed:08x} does not match the footer's {crc:08x}")


def twist_about_z_deg(orientation):
    """Rotation about z of a quaternion (its twist in a swing-twist split), degrees."""
    return math.degrees(2.0 * math.atan2(orientation.z, orientation.w))


def unwrapped_rotation_deg(angles):
    total = 0.0
    for before, after in zip(angles, angles[1:]):
        step = (after - before + 180.0) % 360.0 - 180.0
        total += step
    return total


def read(path):
    with open(path, "rb") as f:
        data = f.read()
    schemas, channels = {}, {}
    metadata = {}
    yaw_deg = []
    last_time = None
    counts = {}
    decoders = DecoderFactory()
    saw_footer = False
    with open(path, "rb") as f:
        # validate_crcs: chunk CRCs and the data section CRC.
        for record in StreamReader(f, validate_crcs=True).records:
            if isinstance(record, Schema):
                schemas[record.id] = record
            elif isinstance(record, Channel):
                channels[record.id] = record
            elif isinstance(record, Metadata):
                metadata[record.name] = record.metadata
            elif isinstance(record, Footer):
                saw_footer = True
            elif isinstance(record, Message):
                if last_time is not None and record.log_time < last_time:
                    raise CheckFailed(
                        f"log time went back from {last_time} to {record.log_time} ns"
                    )
                last_time = record.log_time
                channel = channels[record.channel_id]
                counts[channel.topic] = counts.get(channel.topic, 0) + 1
                decode = decoders.decoder_for(
                    channel.message_encoding, schemas.get(channel.schema_id)
                )
                if decode is None:
                    raise CheckFailed(f"{channel.topic} is not protobuf with a protobuf schema")
                message = decode(record.data)
                if channel.topic == "/bar/pose":
                    if message.frame_id != "world":
                        raise CheckFailed(f"/bar/pose frame_id is {message.frame_id!r}")
                    stamp = message.timestamp.seconds * 1_000_000_000 + message.timestamp.nanos
                    if stamp != record.log_time:
                        raise CheckFailed(
                            f"/bar/pose timestamp {stamp} ns is not its log time {record.log_time}"
                        )
                    yaw_deg.append(twist_about_z_deg(message.pose.orientation))
    if not saw_footer:
        raise CheckFailed("the file has no footer: it was not finished")
    check_summary_crc(data)
    return schemas, channels, metadata, counts, yaw_deg


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("file")
    parser.add_argument("--tolerance-deg", type=float, default=1.0)
    args = parser.parse_args()
    try:
        schemas, channels, metadata, counts, yaw_deg = read(args.file)
        topics = {c.topic: schemas[c.schema_id].name for c in channels.values()}
        expected = dict(EXPECTED_SCHEMAS)
        expected.update({t: s for t, s in OPTIONAL_SCHEMAS.items() if t in topics})
        if topics != expected:
            raise CheckFailed(f"channels {sorted(topics.items())}, expected {sorted(expected.items())}")
        for c in channels.values():
            if c.message_encoding != "protobuf" or schemas[c.schema_id].encoding != "protobuf":
                raise CheckFailed(f"{c.topic} is not protobuf with a protobuf schema")
        if "twirl" not in metadata or "version" not in metadata["twirl"]:
            raise CheckFailed("no 'twirl' metadata record with the version")
        json.loads(metadata["twirl"]["config"])
        if "summary" not in metadata:
            raise CheckFailed("no 'summary' metadata record")
        summary = json.loads(metadata["summary"]["json"])
        if len(yaw_deg) < 2:
            raise CheckFailed("fewer than two /bar/pose messages")
        measured = unwrapped_rotation_deg(yaw_deg)
        reported = summary["rotation_deg"]
        if abs(measured - reported) > args.tolerance_deg:
            raise CheckFailed(
                f"/bar/pose turned {measured:.3f} degrees, the summary says {reported:.3f}"
            )
    except CheckFailed as e:
        print(f"{args.file}: {e}", file=sys.stderr)
        sys.exit(1)
    except Exception as e:  # the reader's own complaints: CRC, truncation, bad records
        print(f"{args.file}: {type(e).__name__}: {e}", file=sys.stderr)
        sys.exit(1)
    total = sum(counts.values())
    print(
        f"{args.file}: ok: {len(channels)} channels, {total} messages, "
        f"rotation {measured:.3f} deg (summary {reported:.3f})"
    )


if __name__ == "__main__":
    main()

#!/usr/bin/python3
"""Reads TensorBoard event files independently of the C++ writer: the record framing and its
masked CRC-32C checked from the format's definition alone (a bitwise CRC, not the writer's
table), each record decoded by Python's protobuf (Debian's python3-protobuf) from the module protoc
makes of the project's train/tensorboard/event.proto. Prints one JSON object:
  {"files": n, "records": n, "file_version": "...", "scalars": {tag: [[step, value, wall_time]]},
   "texts": {tag: "..."}, "plugins": {tag: "text"}}
Exits 1 with one line on a bad length or checksum.
  read_tensorboard.py TB_DIR EVENT_PROTO
"""
import glob
import importlib
import json
import os
import struct
import subprocess
import sys
import tempfile


def crc32c(data):
    crc = 0xFFFFFFFF
    for byte in data:
        crc ^= byte
        for _ in range(8):
            crc = (crc >> 1) ^ (0x82F63B78 if crc & 1 else 0)
    return crc ^ 0xFFFFFFFF


def masked(data):
    c = crc32c(data)
    return (((c >> 15) | (c << 17)) + 0xA282EAD8) & 0xFFFFFFFF


def records(path):
    with open(path, "rb") as f:
        blob = f.read()
    at = 0
    while at < len(blob):
        header = blob[at:at + 8]
        (length,) = struct.unpack("<Q", header)
        (length_crc,) = struct.unpack("<I", blob[at + 8:at + 12])
        if length_crc != masked(header):
            sys.exit(f"{path}: byte {at}: the length's checksum does not match")
        data = blob[at + 12:at + 12 + length]
        (data_crc,) = struct.unpack("<I", blob[at + 12 + length:at + 16 + length])
        if len(data) != length or data_crc != masked(data):
            sys.exit(f"{path}: byte {at}: the record's checksum does not match")
        yield data
        at += 16 + length


def main():
    tb_dir, proto = sys.argv[1:3]
    out_dir = tempfile.mkdtemp()
    proto_dir = os.path.dirname(os.path.abspath(proto))
    subprocess.run(["protoc", "-I", proto_dir, "--python_out", out_dir, os.path.abspath(proto)],
                   check=True)
    sys.path.insert(0, out_dir)
    pb = importlib.import_module(os.path.basename(proto)[:-len(".proto")] + "_pb2")
    result = {"files": 0, "records": 0, "file_version": None, "scalars": {}, "texts": {},
              "plugins": {}}
    for path in sorted(glob.glob(os.path.join(tb_dir, "events.out.tfevents.*"))):
        result["files"] += 1
        for data in records(path):
            result["records"] += 1
            event = pb.Event()
            event.ParseFromString(data)
            if event.HasField("file_version"):
                result["file_version"] = event.file_version
            for v in event.summary.value:
                if v.HasField("simple_value"):
                    result["scalars"].setdefault(v.tag, []).append(
                        [event.step, v.simple_value, event.wall_time])
                elif v.HasField("tensor"):
                    result["texts"][v.tag] = b"".join(v.tensor.string_val).decode()
                    result["plugins"][v.tag] = v.metadata.plugin_data.plugin_name
    print(json.dumps(result))


if __name__ == "__main__":
    main()

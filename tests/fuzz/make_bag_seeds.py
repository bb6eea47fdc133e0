#!/usr/bin/python3
"""Writes the bag fuzzer's seeds (tests/fuzz/corpus/bag): tiny RealSense bags (4 x 3 pixels, two frames) in each
layout, compression and encoding pomeseg reads, by tests/rosbridge/write_realsense_bag.py (the official rosbag
library), then slimmed so that the fuzzer's mutations land on what pomeseg reads: the connection headers lose their
message definitions (several kB of text pomeseg never reads), the bag header its padding, and the index records
(random access only) are dropped; chunks are compressed again as they were. Usage: make_bag_seeds.py OUT_FOLDER
"""
import bz2
import json
import os
import struct
import subprocess
import sys
import tempfile

import roslz4

HERE = os.path.dirname(os.path.abspath(__file__))
WRITER = os.path.join(HERE, "..", "rosbridge", "write_realsense_bag.py")
VARIANTS = {
    "viewer-lz4": [],
    "viewer-bz2-no-joints": ["--compression", "bz2", "--no-joints"],
    "viewer-none-bgr8": ["--compression", "none", "--color-encoding", "bgr8"],
    "viewer-extrinsics": ["--compression", "none", "--color-translation", "0.015,0,0", "--depth-intrinsics",
                          "3,3,2,1.5"],
    "ros-layout": ["--compression", "none", "--layout", "ros", "--color-translation", "0.015,0,0"],
    "ros-no-depth-info": ["--compression", "none", "--layout", "ros", "--no-depth-info"],
}


def records(data):
    """The (header fields, data) of each record in `data`."""
    at = 0
    while at < len(data):
        (header_len,) = struct.unpack_from("<I", data, at)
        header = data[at + 4:at + 4 + header_len]
        at += 4 + header_len
        (data_len,) = struct.unpack_from("<I", data, at)
        body = data[at + 4:at + 4 + data_len]
        at += 4 + data_len
        yield fields(header), body


def fields(header):
    out = []
    at = 0
    while at < len(header):
        (n,) = struct.unpack_from("<I", header, at)
        name, _, value = header[at + 4:at + 4 + n].partition(b"=")
        out.append((name, value))
        at += 4 + n
    return out


def pack_fields(items):
    return b"".join(struct.pack("<I", len(k) + 1 + len(v)) + k + b"=" + v for k, v in items)


def pack_record(header, body):
    h = pack_fields(header)
    return struct.pack("<I", len(h)) + h + struct.pack("<I", len(body)) + body


def slim_records(data):
    out = b""
    for header, body in records(data):
        op = dict(header)[b"op"]
        if op == b"\x03":  # bag header: no padding
            out += pack_record(header, b"")
        elif op in (b"\x04", b"\x06"):  # index data, chunk info: random access only
            continue
        elif op == b"\x07":  # connection: no message definition
            out += pack_record(header, pack_fields([f for f in fields(body) if f[0] != b"message_definition"]))
        elif op == b"\x05":  # chunk: slimmed inside, compressed again
            h = dict(header)
            raw = {b"none": lambda b: b, b"lz4": roslz4.decompress, b"bz2": bz2.decompress}[h[b"compression"]](body)
            inner = slim_records(raw)
            packed = {b"none": lambda b: b, b"lz4": roslz4.compress, b"bz2": bz2.compress}[h[b"compression"]](inner)
            out += pack_record([(b"op", b"\x05"), (b"compression", h[b"compression"]),
                                (b"size", struct.pack("<I", len(inner)))], packed)
        else:
            out += pack_record(header, body)
    return out


def slim(path):
    with open(path, "rb") as f:
        data = f.read()
    magic = b"#ROSBAG V2.0\n"
    assert data.startswith(magic), path
    with open(path, "wb") as f:
        f.write(magic + slim_records(data[len(magic):]))


def main():
    out = sys.argv[1]
    os.makedirs(out, exist_ok=True)
    width, height = 4, 3
    with tempfile.TemporaryDirectory() as work:
        frames = []
        for i in range(2):
            depth = os.path.join(work, "d%d.raw" % i)
            color = os.path.join(work, "c%d.raw" % i)
            with open(depth, "wb") as f:
                f.write(b"".join(struct.pack("<H", 4000 + 10 * p + i) for p in range(width * height)))
            with open(color, "wb") as f:
                f.write(bytes((40 * p + i) % 256 for p in range(3 * width * height)))
            frames.append({"stamp": 100.0 + 0.1 * i, "depth": depth, "color": color,
                           "joints": [0.0, -1.0, 0.0, 2.0, 0.0, 0.5, 3.0 + 0.1 * i]})
        manifest = os.path.join(work, "manifest.json")
        with open(manifest, "w") as f:
            json.dump({"camera": {"width": width, "height": height, "fx": 3.0, "fy": 3.0, "cx": 2.0, "cy": 1.5},
                       "depth_units": 0.000125, "frames": frames}, f)
        for name, options in VARIANTS.items():
            bag = os.path.join(out, name + ".bag")
            subprocess.run([sys.executable, WRITER, manifest, bag] + options, check=True)
            slim(bag)


if __name__ == "__main__":
    main()

#!/usr/bin/python3
"""Writes a RealSense-layout ROS 1 bag (as RealSense Viewer records it) with the official rosbag
library, from raw frames a test prepared: manifest.json lists per frame the stamp, the raw depth
(uint16 little-endian, SR300 units) and colour (RGB) files and the arm's joints.

Usage: write_realsense_bag.py MANIFEST OUT.bag [--no-joints] [--color-encoding E]
       [--color-skew S] [--no-depth-info] [--compression lz4|bz2|none]
"""
import argparse
import json
import os

import genpy
import rosbag
from geometry_msgs.msg import Transform
from sensor_msgs.msg import CameraInfo, Image, JointState
from std_msgs.msg import Float32, UInt32

DEPTH = "/device_0/sensor_0/Depth_0"
COLOR = "/device_0/sensor_1/Color_0"


def camera_info(stamp, k, width, height):
    info = CameraInfo()
    info.header.stamp = stamp
    info.width, info.height = width, height
    info.K = [k["fx"], 0.0, k["cx"], 0.0, k["fy"], k["cy"], 0.0, 0.0, 1.0]
    info.distortion_model = "plumb_bob"
    info.D = [0.0] * 5
    return info


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("manifest")
    parser.add_argument("out")
    parser.add_argument("--no-joints", action="store_true")
    parser.add_argument("--color-encoding", default="rgb8")
    parser.add_argument("--color-skew", type=float, default=0.0)
    parser.add_argument("--no-depth-info", action="store_true")
    parser.add_argument("--compression", default="lz4")
    parser.add_argument("--depth-intrinsics", help="fx,fy,cx,cy of the depth stream (default: the colour's)")
    parser.add_argument("--color-translation",
                        help="tx,ty,tz (m) of the colour stream's extrinsics (tf, librealsense's convention: "
                             "p_colour = R p_depth + t)")
    parser.add_argument("--color-rotation", help="qx,qy,qz,qw of the colour stream's extrinsics")
    args = parser.parse_args()
    with open(args.manifest) as f:
        manifest = json.load(f)
    base = os.path.dirname(os.path.abspath(args.manifest))
    k = manifest["camera"]
    width, height = k["width"], k["height"]
    start = genpy.Time.from_sec(manifest["frames"][0]["stamp"])
    with rosbag.Bag(args.out, "w", compression=args.compression) as bag:
        bag.write("/file_version", UInt32(data=2), start)
        units = Float32(data=manifest["depth_units"])
        bag.write("/device_0/sensor_0/option/Depth_Units/value", units, start)
        identity = Transform()
        identity.rotation.w = 1.0
        bag.write(DEPTH + "/tf/0", identity, start)
        color_tf = Transform()
        color_tf.rotation.w = 1.0
        if args.color_rotation:
            q = list(map(float, args.color_rotation.split(",")))
            color_tf.rotation.x, color_tf.rotation.y, color_tf.rotation.z, color_tf.rotation.w = q
        if args.color_translation:
            color_tf.translation.x, color_tf.translation.y, color_tf.translation.z = map(float, args.color_translation.split(","))
        bag.write(COLOR + "/tf/0", color_tf, start)
        depth_k = dict(k)
        if args.depth_intrinsics:
            depth_k["fx"], depth_k["fy"], depth_k["cx"], depth_k["cy"] = map(float, args.depth_intrinsics.split(","))
        if not args.no_depth_info:
            bag.write(DEPTH + "/info/camera_info", camera_info(start, depth_k, width, height), start)
        bag.write(COLOR + "/info/camera_info", camera_info(start, k, width, height), start)
        for frame in manifest["frames"]:
            t = genpy.Time.from_sec(frame["stamp"])
            if not args.no_joints and frame.get("joints"):
                js = JointState()
                js.header.stamp = t
                js.name = ["head_pan"] + ["right_j%d" % j for j in range(7)]
                js.position = [0.0] + frame["joints"]
                bag.write("/robot/joint_states", js, t)
            depth = Image()
            depth.header.stamp = t
            depth.width, depth.height = width, height
            depth.encoding, depth.step, depth.is_bigendian = "16UC1", 2 * width, 0
            with open(os.path.join(base, frame["depth"]), "rb") as f:
                depth.data = f.read()
            bag.write(DEPTH + "/image/data", depth, t)
            ct = genpy.Time.from_sec(frame["stamp"] + args.color_skew)
            color = Image()
            color.header.stamp = ct
            color.width, color.height = width, height
            color.encoding, color.is_bigendian = args.color_encoding, 0
            with open(os.path.join(base, frame["color"]), "rb") as f:
                rgb = f.read()
            if args.color_encoding == "bgr8":
                rgb = bytes(b for i in range(0, len(rgb), 3) for b in (rgb[i + 2], rgb[i + 1], rgb[i]))
            color.step = 3 * width if args.color_encoding in ("rgb8", "bgr8") else 6 * width
            if args.color_encoding == "bgr16":
                rgb = bytes(b for v in rgb for b in (0, v))
            color.data = rgb
            bag.write(COLOR + "/image/data", color, ct)


if __name__ == "__main__":
    main()

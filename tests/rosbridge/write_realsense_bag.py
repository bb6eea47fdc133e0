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
import struct

import genpy
import rosbag
from geometry_msgs.msg import Transform, TransformStamped
from sensor_msgs.msg import CameraInfo, Image, JointState
from std_msgs.msg import Float32, UInt32

DEPTH = "/device_0/sensor_0/Depth_0"
COLOR = "/device_0/sensor_1/Color_0"
# realsense2_camera's topics and optical frames (--layout ros)
ROS_TOPICS = {"depth_image": "/camera/depth/image_rect_raw", "depth_info": "/camera/depth/camera_info",
              "color_image": "/camera/color/image_raw", "color_info": "/camera/color/camera_info"}
DEPTH_FRAME = "camera_depth_optical_frame"
COLOR_FRAME = "camera_color_optical_frame"


class TFMessage(genpy.Message):
    """tf2_msgs/TFMessage (not packaged for Python on Debian 12): a TransformStamped array on the wire."""
    _md5sum = "94810edda583a504dfda3829e70d7eec"
    _type = "tf2_msgs/TFMessage"
    _has_header = False
    _full_text = "geometry_msgs/TransformStamped[] transforms\n"
    __slots__ = ["transforms"]
    _slot_types = ["geometry_msgs/TransformStamped[]"]

    def __init__(self, transforms=None):
        self.transforms = transforms or []

    def serialize(self, buff):
        buff.write(struct.pack("<I", len(self.transforms)))
        for t in self.transforms:
            t.serialize(buff)


def stamped(parent, child, stamp, t=(0.0, 0.0, 0.0), q=(0.0, 0.0, 0.0, 1.0)):
    m = TransformStamped()
    m.header.stamp = stamp
    m.header.frame_id = parent
    m.child_frame_id = child
    m.transform.translation.x, m.transform.translation.y, m.transform.translation.z = t
    m.transform.rotation.x, m.transform.rotation.y, m.transform.rotation.z, m.transform.rotation.w = q
    return m


def inverse(t, q):
    """The inverse of the rigid transform (t, q): (-R^T t, q*)."""
    x, y, z, w = q
    r = [[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
         [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
         [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]]
    ti = tuple(-sum(r[k][i] * t[k] for k in range(3)) for i in range(3))
    return ti, (-x, -y, -z, w)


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
    parser.add_argument("--tf-unlinked", action="store_true",
                        help="ros layout: the colour optical frame hangs from a root of its own (a broken tf tree)")
    parser.add_argument("--layout", default="viewer", choices=["viewer", "ros"],
                        help="viewer: RealSense Viewer topics with per-stream extrinsics; ros: realsense2_camera topics "
                             "with the extrinsics in /tf_static")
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
        ros = args.layout == "ros"
        depth_image = ROS_TOPICS["depth_image"] if ros else DEPTH + "/image/data"
        depth_info = ROS_TOPICS["depth_info"] if ros else DEPTH + "/info/camera_info"
        color_image = ROS_TOPICS["color_image"] if ros else COLOR + "/image/data"
        color_info = ROS_TOPICS["color_info"] if ros else COLOR + "/info/camera_info"
        if not ros:
            bag.write(DEPTH + "/tf/0", identity, start)
        color_tf = Transform()
        color_tf.rotation.w = 1.0
        if args.color_rotation:
            q = list(map(float, args.color_rotation.split(",")))
            color_tf.rotation.x, color_tf.rotation.y, color_tf.rotation.z, color_tf.rotation.w = q
        if args.color_translation:
            color_tf.translation.x, color_tf.translation.y, color_tf.translation.z = map(float, args.color_translation.split(","))
        if ros:
            # camera_link -> depth frame -> depth optical frame (identities), camera_link -> colour optical frame:
            # the colour camera's pose in the depth camera's, i.e. the inverse of p_colour = R p_depth + t.
            t = (color_tf.translation.x, color_tf.translation.y, color_tf.translation.z)
            q = (color_tf.rotation.x, color_tf.rotation.y, color_tf.rotation.z, color_tf.rotation.w)
            ti, qi = inverse(t, q)
            bag.write("/tf_static", TFMessage([stamped("camera_link", "camera_depth_frame", start),
                                               stamped("camera_depth_frame", DEPTH_FRAME, start),
                                               stamped("other_link" if args.tf_unlinked else "camera_link",
                                                       COLOR_FRAME, start, ti, qi)]), start)
        else:
            bag.write(COLOR + "/tf/0", color_tf, start)
        depth_k = dict(k)
        if args.depth_intrinsics:
            depth_k["fx"], depth_k["fy"], depth_k["cx"], depth_k["cy"] = map(float, args.depth_intrinsics.split(","))
        if not args.no_depth_info:
            bag.write(depth_info, camera_info(start, depth_k, width, height), start)
        bag.write(color_info, camera_info(start, k, width, height), start)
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
            depth.header.frame_id = DEPTH_FRAME if ros else ""
            depth.width, depth.height = width, height
            depth.encoding, depth.step, depth.is_bigendian = "16UC1", 2 * width, 0
            with open(os.path.join(base, frame["depth"]), "rb") as f:
                depth.data = f.read()
            bag.write(depth_image, depth, t)
            ct = genpy.Time.from_sec(frame["stamp"] + args.color_skew)
            color = Image()
            color.header.stamp = ct
            color.header.frame_id = COLOR_FRAME if ros else ""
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
            bag.write(color_image, color, ct)


if __name__ == "__main__":
    main()

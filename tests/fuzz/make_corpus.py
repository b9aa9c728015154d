#!/usr/bin/python3
"""Seed corpora for the fuzz targets, from the project's datasets/ and small pieces of the data
root's files. Usage: make_corpus.py OUT_DIR SOURCE_DIR DATA_ROOT"""
import glob
import os
import struct
import sys
import zlib

out, src, data = sys.argv[1], sys.argv[2], sys.argv[3]


def put(target, name, content):
    d = os.path.join(out, target)
    os.makedirs(d, exist_ok=True)
    with open(os.path.join(d, name), "wb") as f:
        f.write(content if isinstance(content, bytes) else content.encode())


def tiny_png(w, h):
    raw = b"".join(b"\x00" + bytes([254 if (x + y) % 3 else 0 for x in range(w)]) for y in range(h))
    chunk = lambda t, d: struct.pack(">I", len(d)) + t + d + struct.pack(">I", zlib.crc32(t + d) & 0xFFFFFFFF)
    return (b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", w, h, 8, 0, 0, 0, 0))
            + chunk(b"IDAT", zlib.compress(raw)) + chunk(b"IEND", b""))


for f in sorted(glob.glob(os.path.join(src, "datasets", "scenarios", "*.json"))):
    put("scenario_json", os.path.basename(f), open(f, "rb").read())
for name in ["ZAM_Tutorial-1_2_T-1.xml", "FRA_Anglet-1_1_T-1.xml"]:
    f = os.path.join(data, "commonroad", "scenarios", name)
    if os.path.exists(f):
        put("commonroad", name, open(f, "rb").read())
for f in sorted(glob.glob(os.path.join(data, "racetracks", "tracks", "*.csv")))[:3]:
    put("track_csv", os.path.basename(f), open(f, "rb").read())
put("track_csv", "square.csv", "# x_m,y_m,w_tr_right_m,w_tr_left_m\n0,0,3,3\n50,0,3,3\n50,50,3,3\n0,50,3,3\n")
put("ros_map", "yaml", b"\x00" + b"image: map.pgm\nresolution: 0.05\norigin: [-1.0, -2.0, 0.0]\n"
    b"negate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n")
put("ros_map", "pgm", b"\x01" + b"P5\n4 3\n255\n" + bytes([0, 254, 205, 254] * 3))
put("ros_map", "pgm_ascii", b"\x01" + b"P2\n2 2\n255\n0 254\n205 254\n")
put("ros_map", "png", b"\x02" + tiny_png(6, 5))
for byte, rel, size in [(1, "lidar/kitti/kitti_000008.bin", 16 * 256), (0, "lidar/nuscenes/n015_lidar_top.pcd.bin", 20 * 256)]:
    f = os.path.join(data, rel)
    if os.path.exists(f):
        put("point_cloud", os.path.basename(f), bytes([byte]) + open(f, "rb").read(size))

#!/usr/bin/env python3
"""make_seeds.py NAME DIR: small valid inputs for fuzz target NAME (no numpy needed)."""
import io
import json
import struct
import sys
import zipfile
from pathlib import Path


def npy(descr, shape, payload, fortran=False):
    header = "{'descr': '%s', 'fortran_order': %s, 'shape': (%s), }" % (
        descr, "True" if fortran else "False", "".join(f"{d}," for d in shape))
    pad = 64 - (10 + len(header) + 1) % 64
    header = header + " " * pad + "\n"
    return b"\x93NUMPY\x01\x00" + struct.pack("<H", len(header)) + header.encode() + payload


def npz(members, compress):
    buf = io.BytesIO()
    with zipfile.ZipFile(buf, "w", zipfile.ZIP_DEFLATED if compress else zipfile.ZIP_STORED) as z:
        for name, data in members.items():
            z.writestr(name + ".npy", data)
    return buf.getvalue()


def seeds(name):
    if name == "npy":
        u8 = npy("|u1", (3, 4), bytes(range(12)))
        f4 = npy("<f4", (2, 2), struct.pack("<4f", 1, 2, 3, 4), fortran=True)
        empty = npy("<i8", (0,), b"")
        return {"u8.npy": u8, "f4.npy": f4, "empty.npy": empty,
                "labels.npz": npz({"semantics": u8, "mask": npy("|b1", (5,), b"\x01\x00\x01\x00\x01")}, True),
                "stored.npz": npz({"a": f4}, False)}
    if name == "nuscenes_tables":
        sd = [{"token": "a" * 32, "sample_token": "b" * 32, "ego_pose_token": "c" * 32,
               "calibrated_sensor_token": "d" * 32, "timestamp": 1532402927647951, "fileformat": "pcd",
               "is_key_frame": True, "height": 0, "width": 0, "filename": "samples/LIDAR_TOP/x.pcd.bin",
               "prev": "", "next": ""}]
        ann = [{"token": "e" * 32, "sample_token": "b" * 32, "instance_token": "f" * 32, "visibility_token": "4",
                "attribute_tokens": ["0" * 32], "translation": [1.0, 2.0, 0.5], "size": [1.9, 4.5, 1.6],
                "rotation": [1.0, 0.0, 0.0, 0.0], "prev": "", "next": "", "num_lidar_pts": 10, "num_radar_pts": 0}]
        return {"sample_data.json": json.dumps(sd).encode(), "sample_annotation.json": json.dumps(ann).encode()}
    if name == "openocc_index":
        grid = {"name": "openocc_v1", "min": [-50, -50, -5], "voxel_size": [0.5, 0.5, 0.5], "dims": [200, 200, 16]}
        index = {"format": "openocc_v1", "class_order": "openocc", "frame": "lidar", "grid": grid,
                 "scenes": {"scene-0001": {"tok": {"occ_path": "scene-0001/tok_occ.npy"}}}}
        published = {"scene-0001": {"tok": {"occ_path": "a.npy", "flow_path": "b.npy"}}}
        return {"index.json": json.dumps(index).encode(), "published.json": json.dumps(published).encode()}
    if name == "yaml_config":
        return {"minimal.yaml": b"name: x\nnet: {generate: {kind: grid}}\nego: {route: [A0B0]}\n"}
    if name == "scenario":
        return {"minimal.yaml": b"name: x\nnet: {generate: {kind: grid}}\nego: {route: [A0B0]}\n"
                                b"traffic_lights: [{id: B0, phases: [{state: r, duration: 15}, {state: G, duration: 30}]}]\n"
                                b"expect: [{row: Bbox GT, fails: [no_at_fault_collision]}]\nseeds: [0, 1]\n"}
    if name == "map_expansion":
        nodes = [{"token": f"n{i}", "x": float(x), "y": float(y)} for i, (x, y) in enumerate([(0, 0), (10, 0), (10, 10), (0, 10)])]
        expansion = {"version": "1.3", "node": nodes,
                     "line": [{"token": "l0", "node_tokens": ["n0", "n1"]}],
                     "polygon": [{"token": "p0", "exterior_node_tokens": ["n0", "n1", "n2", "n3"], "holes": []}],
                     "drivable_area": [{"token": "d0", "polygon_tokens": ["p0"]}],
                     "lane": [{"token": "a0", "polygon_token": "p0"}],
                     "lane_divider": [{"token": "ld0", "line_token": "l0"}]}
        return {"expansion.json": json.dumps(expansion).encode()}
    raise SystemExit(f"make_seeds.py: unknown target {name}")


def main():
    name, out = sys.argv[1], Path(sys.argv[2])
    out.mkdir(parents=True, exist_ok=True)
    for file, data in seeds(name).items():
        (out / file).write_bytes(data)


if __name__ == "__main__":
    main()

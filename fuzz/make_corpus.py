#!/usr/bin/env python3
"""Writes the seed corpora fuzz/corpus/<target>/ from the third-party benchmark data
(data/third_party) and the repo's own files, cropped small (docs/reliability.md).
Deterministic: running it again gives the same files. Usage:
    python3 fuzz/make_corpus.py [--shared data/third_party]
"""
import argparse
import os
import shutil
import struct

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def put(target, name, data):
    d = os.path.join(ROOT, "fuzz", "corpus", target)
    os.makedirs(d, exist_ok=True)
    if isinstance(data, str):
        data = data.encode()
    with open(os.path.join(d, name), "wb") as f:
        f.write(data)


def read(path):
    with open(path, "rb") as f:
        return f.read()


def crop_movingai(text, w, h, crlf=False, final_newline=True):
    lines = text.decode().replace("\r\n", "\n").split("\n")
    i = lines.index("map")
    rows = [r[:w] for r in lines[i + 1:i + 1 + h]]
    nl = "\r\n" if crlf else "\n"
    out = nl.join(["type octile", "height %d" % len(rows), "width %d" % w, "map"] + rows)
    return out + (nl if final_newline else "")


def parse_pgm(b):
    # header: magic, width, height, maxval (no comments in the shared files)
    parts = b.split(maxsplit=4)
    assert parts[0] == b"P5"
    w, h, maxval = int(parts[1]), int(parts[2]), int(parts[3])
    data = parts[4] if len(parts) > 4 else b""
    # NB: split() may eat leading whitespace-valued pixels; locate the data exactly
    off = len(b) - w * h
    return w, h, maxval, list(b[off:])


def pgm(w, h, maxval, pix, binary=True, comment=None):
    head = ("P5" if binary else "P2") + "\n" + ("# %s\n" % comment if comment else "") + \
        "%d %d\n%d\n" % (w, h, maxval)
    if not binary:
        rows = [" ".join(str(v) for v in pix[r * w:(r + 1) * w]) for r in range(h)]
        return (head + "\n".join(rows) + "\n").encode()
    if maxval < 256:
        return head.encode() + bytes(pix)
    return head.encode() + b"".join(struct.pack(">H", v) for v in pix)


def crop_pixels(w, pix, x0, y0, cw, ch):
    return [pix[(y0 + r) * w + x0 + c] for r in range(ch) for c in range(cw)]


def npy(descr, shape, data, fortran=False, major=1):
    d = "{'descr': '%s', 'fortran_order': %s, 'shape': %s, }" % (
        descr, "True" if fortran else "False",
        "(" + ", ".join(str(s) for s in shape) + ("," if len(shape) == 1 else "") + ")")
    pre = 10 if major == 1 else 12
    while (pre + len(d) + 1) % 64 != 0:
        d += " "
    d += "\n"
    out = b"\x93NUMPY" + bytes([major, 0])
    out += struct.pack("<H" if major == 1 else "<I", len(d))
    return out + d.encode() + data


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--shared", default=os.path.join(ROOT, "data", "third_party"))
    ap.add_argument("--trace", help="a trace of `chargenav simulate --trace` to crop into the trace seeds "
                    "(without it the committed trace seeds are kept)")
    a = ap.parse_args()
    sh = a.shared
    corpus = os.path.join(ROOT, "fuzz", "corpus")
    if os.path.isdir(corpus):
        for t in os.listdir(corpus):
            if t != "fuzz_trace" or a.trace:
                shutil.rmtree(os.path.join(corpus, t))

    # MovingAI maps: two small maps whole, crops of the large ones (Berlin with CRLF
    # and no final newline, as the original).
    mai = os.path.join(sh, "movingai")
    for n in ["arena.map", "maze-32-32-2.map", "room-32-32-4.map"]:
        put("fuzz_movingai_map", n, read(os.path.join(mai, n)))
    put("fuzz_movingai_map", "berlin_crop.map",
        crop_movingai(read(os.path.join(mai, "Berlin_0_256.map")), 24, 20, crlf=True, final_newline=False))
    put("fuzz_movingai_map", "den520d_crop.map", crop_movingai(read(os.path.join(mai, "den520d.map")), 30, 24))
    put("fuzz_movingai_map", "tiny.map", "type octile\nwidth 4\nheight 3\nmap\n@..T\n.GS.\nW..O\n\n")

    # MovingAI scenarios: the first lines of three files (2011 %g and MAPF %.8f styles).
    for n, k in [("arena.map.scen", 12), ("den520d.map.scen", 8), ("maze-32-32-2-random-1.scen", 10)]:
        lines = read(os.path.join(mai, n)).split(b"\n")
        put("fuzz_movingai_scen", n, b"\n".join(lines[:k]) + b"\n")

    # ROS yaml: the shared yaml files, naming the target's fixed image m.pgm.
    ros = os.path.join(sh, "ros")
    for n in sorted(os.listdir(ros)):
        if n.endswith(".yaml"):
            t = read(os.path.join(ros, n)).decode()
            t = "\n".join("image: m.pgm" if l.startswith("image:") else l for l in t.split("\n"))
            put("fuzz_ros_yaml", n, t)
    t = read(os.path.join(sh, "barn", "map_files", "yaml_0.yaml")).decode()
    put("fuzz_ros_yaml", "barn_yaml_0.yaml",
        "\n".join("image: m.pgm" if l.startswith("image:") else l for l in t.split("\n")))

    # PGM: one flags byte (negate, scale mode, unknown free), then the image. Crops of
    # the depot map in P5/P2 at 8 and 16 bits, and the BARN image whole.
    w, h, mv, pix = parse_pgm(read(os.path.join(ros, "depot.pgm")))
    cw, ch = 40, 24
    crop = crop_pixels(w, pix, 200, 140, cw, ch)
    put("fuzz_pgm", "depot_p5_8.pgm", b"\x00" + pgm(cw, ch, 255, crop))
    put("fuzz_pgm", "depot_p2_8.pgm", b"\x01" + pgm(cw, ch, 255, crop, binary=False, comment="crop"))
    wide = [v * 257 for v in crop]
    put("fuzz_pgm", "depot_p5_16.pgm", b"\x02" + pgm(cw, ch, 65535, wide))
    put("fuzz_pgm", "depot_p2_16.pgm", b"\x04" + pgm(cw, 6, 65535, wide[:cw * 6], binary=False))
    put("fuzz_pgm", "barn_0.pgm", b"\x00" + read(os.path.join(sh, "barn", "map_files", "map_pgm_0.pgm")))
    put("fuzz_pgm", "tiny_p2_15.pgm", b"\x03" + b"P2\n# c\n3 2\n15\n0 15 7\n3 # x\n 12 9\n")

    # NPY: a BARN grid and path whole, and small arrays of the other dtypes/orders/versions.
    put("fuzz_npy", "grid_0.npy", read(os.path.join(sh, "barn", "grid_files", "grid_0.npy")))
    put("fuzz_npy", "path_0.npy", read(os.path.join(sh, "barn", "path_files", "path_0.npy")))
    put("fuzz_npy", "u1_c.npy", npy("|u1", (3, 4), bytes([0, 1, 0, 0, 1, 1, 0, 0, 0, 0, 0, 1])))
    put("fuzz_npy", "b1_f.npy", npy("|b1", (2, 3), bytes([1, 0, 0, 1, 0, 1]), fortran=True))
    put("fuzz_npy", "i2_be_v2.npy", npy(">i2", (2, 2), struct.pack(">4h", 0, 1, -1, 0), major=2))
    put("fuzz_npy", "i4_path_v3.npy", npy("<i4", (3, 2), struct.pack("<6i", 1, 0, 2, 1, 3, 2), major=3))
    put("fuzz_npy", "u8_1d.npy", npy("<u8", (2,), struct.pack("<2Q", 5, 7)))

    # Text grids: the repo's paper maps and scenario maps (the parking garage cropped).
    for n in ["paper_10x10.txt", "paper_20x20.txt", "paper_45x45.txt"]:
        put("fuzz_text_grid", n, read(os.path.join(ROOT, "data", "maps", n)))
    put("fuzz_text_grid", "paper_fusion_20x20.txt",
        read(os.path.join(ROOT, "data", "scenarios", "maps", "paper_fusion_20x20.txt")))
    garage = read(os.path.join(ROOT, "data", "scenarios", "maps", "parking_garage.txt")).decode().split("\n")
    head = [l for l in garage if l.startswith("#")]
    rows = [l for l in garage if l and not l.startswith("#")]
    put("fuzz_text_grid", "parking_crop.txt", "\n".join(head + [r[:40] for r in rows[:20]]) + "\n")
    put("fuzz_text_grid", "crlf.txt", "# resolution: 0.25\r\n# origin: -1 2.5\r\nS.#\r\n..G\r\n")

    # Scenarios: the repo's own scenario files (maps resolve against data/scenarios, so
    # the BARN and ROS files' ../../third_party/ paths, relative to their subfolder, become
    # ${CHARGENAV_SHARED_DATA}/, which fuzz_scenario sets to data/third_party).
    sc = os.path.join(ROOT, "data", "scenarios")
    def placeholder(b):
        return b.replace(b"../../third_party/", b"${CHARGENAV_SHARED_DATA}/")
    for n in ["paper_moving.yaml", "paper_unknown.yaml", "parking_garage.yaml"]:
        put("fuzz_scenario", n, read(os.path.join(sc, n)))
    put("fuzz_scenario", "barn_000.yaml", placeholder(read(os.path.join(sc, "barn", "barn_000.yaml"))))
    for n in ["smoothers_world.yaml"]:  # NB: the depot map (185k cells) makes each input slow
        p = os.path.join(sc, "ros", n)
        if os.path.exists(p):
            put("fuzz_scenario", "ros_" + n, placeholder(read(p)))

    # Traces: a real trace cropped to a few steps (the map, scenario and global
    # paths kept), and a minimal one.
    if a.trace:
        import json
        with open(a.trace) as f:
            tr = json.load(f)
        steps = tr.get("steps", [])
        for name, keep in [("trace_3_steps.json", [0, 1, len(steps) // 2]), ("trace_1_step.json", [len(steps) - 1])]:
            t = dict(tr)
            t["steps"] = [steps[i] for i in keep if 0 <= i < len(steps)]
            for s_ in t["steps"]:
                if isinstance(s_.get("candidates"), list):
                    s_["candidates"] = s_["candidates"][:4]
            put("fuzz_trace", name, json.dumps(t, separators=(",", ":")))
        put("fuzz_trace", "minimal.json", json.dumps({
            "map": {"width": 3, "height": 2, "resolution": 0.5, "origin": [0, 0], "rows": ["..#", "#.."]},
            "steps": [{"t": 0, "pose": [0.25, 0.25, 0]}, {"t": 0.1, "pose": [0.3, 0.25, 0.1]}]}))

    # CLI parsing: one selector byte (0 parse_xy, 1 resolve_cell metres, 2 --cells,
    # 3 --footprint, 4 split_list, 5 parse_ints, 6 parse_doubles), then the text.
    for i, t in enumerate(["1.5,2", "-0.25,3.75", "4,5", "0.6,0.5", "improved, traditional,dijkstra",
                           "10,20,45", "0.1, 0.2,0.35"]):
        put("fuzz_cli_parse", "seed_%d" % i, bytes([i]) + t.encode())
    put("fuzz_cli_parse", "seed_7", b"\x00nan,1")
    put("fuzz_cli_parse", "seed_8", b"\x011e308,-1e308")


if __name__ == "__main__":
    main()

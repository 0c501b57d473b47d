#!/usr/bin/python3
"""Inputs of the benchmark suite (scripts/bench_suite.sh) that are not shared data files.

  suite_inputs.py synthetic block|comb POINTS.pcd REFERENCE.ply [--points N] [--seed S]
      An exact closed polyhedron and N points sampled uniformly by area on it (binary PCD, float
      x y z, no normals). The surface is the boundary of a union of cells of a rectilinear grid
      (every boundary quad split into two triangles, outward oriented, vertices shared), so the
      reference is exact: no tessellation error, sharp edges stay sharp.
      block: a staircase block 1 x 0.6 x 0.5 of three steps (convex and concave right-angle edges,
             corners): the sharp-feature case.
      comb:  a bar 1 x 0.15 x 0.3 with six teeth 0.04 thick, 0.6 long, gaps of 0.152: the
             thin-parts case (teeth of ~5 point spacings at 50k points, 3 % of the diagonal).
  suite_inputs.py finite IN.pcd OUT.pcd
      The finite points of an ASCII PCD (an organized cloud with NaN voids, e.g. the output of
      pcl_cyberware2pcd) as an unorganized binary PCD, float x y z.
  suite_inputs.py sample MESH.ply POINTS.pcd --points N [--seed S] [--normals]
      N points sampled uniformly by area on a binary little-endian PLY's triangles (faces of three
      vertices, or one `tristrips` list as in shared/data/igea/igea.ply), e.g. the millions of
      points of scripts/bench_large.sh; --normals adds each point's triangle normal, oriented
      so that the mesh's signed volume is positive (the peers' input).
  suite_inputs.py box CLOUD.pcd
      "xmin,xmax,ymin,ymax,zmin,zmax" of the finite points of a PCD (ASCII or binary, float x y z
      first), the -box of pcl_simplex_render.

Only numpy is needed (no Open3D: the measurement of the suite does not depend on it).
"""
import argparse
import struct
import sys

import numpy as np


# ---------------------------------------------------------------------------------------------
# Polyhedra from grid cells

def cell_boundary(xs, ys, zs, filled):
    """Triangles of the boundary of the filled cells (filled[i, j, k] for the cell
    [xs[i], xs[i+1]] x [ys[j], ys[j+1]] x [zs[k], zs[k+1]]), outward oriented. Returns
    (vertices (n, 3), triangles (m, 3)) with the grid nodes in use as vertices."""
    filled = np.asarray(filled, dtype=bool)
    nx, ny, nz = filled.shape
    assert (len(xs), len(ys), len(zs)) == (nx + 1, ny + 1, nz + 1)
    pad = np.zeros((nx + 2, ny + 2, nz + 2), dtype=bool)
    pad[1:-1, 1:-1, 1:-1] = filled
    coords = (np.asarray(xs, float), np.asarray(ys, float), np.asarray(zs, float))
    node_id = {}
    vertices = []
    triangles = []

    def node(i, j, k):
        key = (i, j, k)
        if key not in node_id:
            node_id[key] = len(vertices)
            vertices.append((coords[0][i], coords[1][j], coords[2][k]))
        return node_id[key]

    for axis in range(3):
        u, v = [a for a in range(3) if a != axis]
        step = [0, 0, 0]
        step[axis] = 1
        for i in range(nx):
            for j in range(ny):
                for k in range(nz):
                    if not filled[i, j, k]:
                        continue
                    c = (i, j, k)
                    for side in (-1, 1):
                        n = (c[0] + side * step[0] + 1, c[1] + side * step[1] + 1, c[2] + side * step[2] + 1)
                        if pad[n]:
                            continue
                        # The face of cell c on this side: its plane index along axis, its 4 corners.
                        base = list(c)
                        base[axis] += 1 if side > 0 else 0
                        corners = []
                        for du, dv in ((0, 0), (1, 0), (1, 1), (0, 1)):
                            p = list(base)
                            p[u] += du
                            p[v] += dv
                            corners.append(node(*p))
                        # (u, v, axis) is right-handed for axis 0 (y, z, x), 1 (x, z, y: left), 2 (x, y, z).
                        right_handed = axis != 1
                        if (side > 0) != right_handed:
                            corners.reverse()
                        a, b, cc, d = corners
                        triangles.append((a, b, cc))
                        triangles.append((a, cc, d))
    return np.array(vertices, float), np.array(triangles, np.int64)


def staircase_block():
    """Three steps: cells (i, j) of a 3 x 3 grid in x-y with i + j <= 2, one cell deep in z."""
    xs = [0.0, 1.0 / 3.0, 2.0 / 3.0, 1.0]
    ys = [0.0, 0.2, 0.4, 0.6]
    zs = [0.0, 0.5]
    filled = np.zeros((3, 3, 1), bool)
    for i in range(3):
        for j in range(3):
            filled[i, j, 0] = i + j <= 2
    return cell_boundary(xs, ys, zs, filled)


def comb(teeth=6, thickness=0.04, length=1.0, bar=0.15, tooth=0.6, depth=0.3):
    """A bar [0, length] x [0, bar] x [0, depth] with `teeth` teeth of the given thickness in x,
    from y = bar to bar + tooth, the first and last flush with the bar's ends."""
    pitch = (length - thickness) / (teeth - 1)
    xs = sorted(set([0.0, length] + [t * pitch for t in range(teeth)] + [t * pitch + thickness for t in range(teeth)]))
    ys = [0.0, bar, bar + tooth]
    zs = [0.0, depth]
    filled = np.zeros((len(xs) - 1, 2, 1), bool)
    filled[:, 0, 0] = True
    for i in range(len(xs) - 1):
        mid = 0.5 * (xs[i] + xs[i + 1])
        filled[i, 1, 0] = any(t * pitch <= mid <= t * pitch + thickness for t in range(teeth))
    return cell_boundary(xs, ys, zs, filled)


def check_closed_manifold(tris):
    """Every edge in exactly two triangles, in opposite directions (closed, oriented)."""
    directed = {}
    for t in tris:
        for a, b in ((t[0], t[1]), (t[1], t[2]), (t[2], t[0])):
            directed[(a, b)] = directed.get((a, b), 0) + 1
    for (a, b), n in directed.items():
        if n != 1 or directed.get((b, a), 0) != 1:
            raise SystemExit("internal error: the polyhedron is not a closed oriented manifold at edge %d-%d" % (a, b))


def sample_uniform(v, t, n, seed, normals=False):
    """n points uniform by area on the triangles (and, with normals, their unit triangle normals
    flipped as a whole when the signed volume is negative)."""
    rng = np.random.default_rng(seed)
    a, b, c = v[t[:, 0]], v[t[:, 1]], v[t[:, 2]]
    cr = np.cross(b - a, c - a)
    area = 0.5 * np.linalg.norm(cr, axis=1)
    tri = rng.choice(len(t), size=n, p=area / area.sum())
    r1 = np.sqrt(rng.random(n))
    r2 = rng.random(n)
    p = (1 - r1)[:, None] * a[tri] + (r1 * (1 - r2))[:, None] * b[tri] + (r1 * r2)[:, None] * c[tri]
    if not normals:
        return p, area.sum()
    sign = 1.0 if np.einsum("ij,ij->", a, cr) >= 0.0 else -1.0 # 6 x signed volume
    nrm = sign * cr[tri] / np.maximum(2.0 * area[tri], 1e-300)[:, None]
    return np.hstack([p, nrm]), area.sum()


# ---------------------------------------------------------------------------------------------
# File formats

def write_pcd_xyz(path, p):
    """Binary PCD of float x y z, or x y z normal_x normal_y normal_z for six columns."""
    p = np.ascontiguousarray(p, dtype="<f4")
    fields = "x y z" if p.shape[1] == 3 else "x y z normal_x normal_y normal_z"
    k = p.shape[1]
    header = ("# .PCD v0.7 - Point Cloud Data file format\nVERSION 0.7\nFIELDS %s\nSIZE %s\nTYPE %s\n"
              "COUNT %s\nWIDTH %d\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS %d\nDATA binary\n"
              % (fields, " ".join(["4"] * k), " ".join(["F"] * k), " ".join(["1"] * k), len(p), len(p)))
    with open(path, "wb") as f:
        f.write(header.encode("ascii"))
        f.write(p.tobytes())


def write_ply_mesh(path, v, t):
    header = ("ply\nformat binary_little_endian 1.0\nelement vertex %d\nproperty double x\nproperty double y\n"
              "property double z\nelement face %d\nproperty list uchar int vertex_indices\nend_header\n" % (len(v), len(t)))
    with open(path, "wb") as f:
        f.write(header.encode("ascii"))
        f.write(np.ascontiguousarray(v, dtype="<f8").tobytes())
        rec = np.zeros(len(t), dtype=[("n", "u1"), ("i", "<i4", (3,))])
        rec["n"] = 3
        rec["i"] = t
        f.write(rec.tobytes())


PLY_TYPES = {"char": "i1", "uchar": "u1", "int8": "i1", "uint8": "u1", "short": "<i2", "ushort": "<u2",
             "int16": "<i2", "uint16": "<u2", "int": "<i4", "uint": "<u4", "int32": "<i4", "uint32": "<u4",
             "float": "<f4", "float32": "<f4", "double": "<f8", "float64": "<f8"}


def read_ply_triangles(path):
    """Vertices (n, 3) and triangles (m, 3) of a binary little-endian PLY whose faces are
    triangles or one tristrips list (-1 restarts a strip)."""
    raw = open(path, "rb").read()
    end = raw.index(b"end_header")
    end = raw.index(b"\n", end) + 1
    lines = raw[:end].decode("ascii", "replace").splitlines()
    if not lines or lines[0].strip() != "ply" or "format binary_little_endian" not in raw[:end].decode("ascii", "replace"):
        raise SystemExit("%s: not a binary little-endian PLY" % path)
    elements = []
    for line in lines:
        w = line.split()
        if not w:
            continue
        if w[0] == "element":
            elements.append((w[1], int(w[2]), []))
        elif w[0] == "property":
            elements[-1][2].append(w[1:])
    pos = end
    v = None
    tris = None
    for name, count, props in elements:
        if all(pr[0] != "list" for pr in props):
            dt = np.dtype([(pr[1], PLY_TYPES[pr[0]]) for pr in props])
            rec = np.frombuffer(raw, dtype=dt, count=count, offset=pos)
            pos += dt.itemsize * count
            if name == "vertex":
                v = np.stack([rec["x"], rec["y"], rec["z"]], axis=1).astype(float)
            continue
        if len(props) != 1:
            raise SystemExit("%s: element %s mixes a list with other properties" % (path, name))
        _, ct, it, _ = props[0]
        cdt, idt = np.dtype(PLY_TYPES[ct]), np.dtype(PLY_TYPES[it])
        if name == "face":
            first = int(np.frombuffer(raw, dtype=cdt, count=1, offset=pos)[0]) if count else 3
            rec_dt = np.dtype([("n", cdt), ("i", idt, (3,))])
            rec = np.frombuffer(raw, dtype=rec_dt, count=count, offset=pos) if first == 3 else None
            if rec is None or np.any(rec["n"] != 3):
                raise SystemExit("%s: faces that are not triangles" % path)
            tris = rec["i"].astype(np.int64)
            pos += rec_dt.itemsize * count
        elif name == "tristrips":
            out = []
            for _ in range(count):
                n = int(np.frombuffer(raw, dtype=cdt, count=1, offset=pos)[0])
                pos += cdt.itemsize
                idx = np.frombuffer(raw, dtype=idt, count=n, offset=pos).astype(np.int64)
                pos += idt.itemsize * n
                for strip in np.split(idx, np.where(idx < 0)[0]):
                    strip = strip[strip >= 0]
                    for k in range(len(strip) - 2):
                        a, b, c = strip[k], strip[k + 1], strip[k + 2]
                        if a != b and b != c and a != c:
                            out.append((a, b, c) if k % 2 == 0 else (b, a, c))
            tris = np.array(out, dtype=np.int64)
        else:
            raise SystemExit("%s: unexpected list element %s" % (path, name))
    if v is None or tris is None or len(tris) == 0:
        raise SystemExit("%s: no vertices or no triangles" % path)
    return v, tris


PCD_TYPES = {("F", 4): "f4", ("F", 8): "f8", ("I", 1): "i1", ("I", 2): "i2", ("I", 4): "i4", ("I", 8): "i8",
             ("U", 1): "u1", ("U", 2): "u2", ("U", 4): "u4", ("U", 8): "u8"}


def read_pcd_xyz(path):
    """x, y, z of an ASCII or binary PCD (not binary_compressed)."""
    raw = open(path, "rb").read()
    header = {}
    pos = 0
    while True:
        end = raw.index(b"\n", pos)
        line = raw[pos:end].decode("ascii", "replace").strip()
        pos = end + 1
        if not line or line.startswith("#"):
            continue
        key, _, value = line.partition(" ")
        header[key.upper()] = value.split()
        if key.upper() == "DATA":
            break
    fields = header["FIELDS"]
    sizes = [int(s) for s in header["SIZE"]]
    types = header["TYPE"]
    counts = [int(c) for c in header.get("COUNT", ["1"] * len(fields))]
    n = int(header["POINTS"][0])
    mode = header["DATA"][0]
    if mode == "ascii":
        cols = []
        for f, c in zip(fields, counts):
            cols += [f] * c
        text = raw[pos:].decode("ascii").split()
        values = np.array(text[: n * len(cols)], dtype=float).reshape(n, len(cols))
        return np.stack([values[:, cols.index(a)] for a in "xyz"], axis=1)
    if mode != "binary":
        raise SystemExit("%s: DATA %s is not supported here (ascii or binary)" % (path, mode))
    dtype = np.dtype([(f if c == 1 else f, "<" + PCD_TYPES[(t, s)], (c,) if c > 1 else ())
                      for f, s, t, c in zip(fields, sizes, types, counts)])
    rec = np.frombuffer(raw, dtype=dtype, count=n, offset=pos)
    return np.stack([rec[a].astype(float) for a in "xyz"], axis=1)


# ---------------------------------------------------------------------------------------------

def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = ap.add_subparsers(dest="cmd", required=True)
    s = sub.add_parser("synthetic")
    s.add_argument("shape", choices=["block", "comb"])
    s.add_argument("points")
    s.add_argument("reference")
    s.add_argument("--points", dest="n", type=int, default=50000)
    s.add_argument("--seed", type=int, default=7)
    f = sub.add_parser("finite")
    f.add_argument("inp")
    f.add_argument("out")
    m = sub.add_parser("sample")
    m.add_argument("mesh")
    m.add_argument("points")
    m.add_argument("--points", dest="n", type=int, required=True)
    m.add_argument("--seed", type=int, default=7)
    m.add_argument("--normals", action="store_true")
    b = sub.add_parser("box")
    b.add_argument("cloud")
    a = ap.parse_args()

    if a.cmd == "synthetic":
        v, t = staircase_block() if a.shape == "block" else comb()
        check_closed_manifold(t)
        p, area = sample_uniform(v, t, a.n, a.seed)
        write_ply_mesh(a.reference, v, t)
        write_pcd_xyz(a.points, p)
        diag = float(np.linalg.norm(v.max(0) - v.min(0)))
        print("%s: %d vertices, %d triangles, area %.4f, diagonal %.4f; %d points, spacing ~%.4f"
              % (a.shape, len(v), len(t), area, diag, a.n, np.sqrt(area / a.n)))
    elif a.cmd == "sample":
        v, t = read_ply_triangles(a.mesh)
        p, area = sample_uniform(v, t, a.n, a.seed, a.normals)
        write_pcd_xyz(a.points, p)
        print("%s: %d triangles, area %.6g; %d points, spacing ~%.4g" % (a.mesh, len(t), area, a.n, np.sqrt(area / a.n)))
    elif a.cmd == "finite":
        p = read_pcd_xyz(a.inp)
        keep = np.all(np.isfinite(p), axis=1)
        write_pcd_xyz(a.out, p[keep])
        print("%d of %d points finite -> %s" % (keep.sum(), len(p), a.out))
    else:
        p = read_pcd_xyz(a.cloud)
        p = p[np.all(np.isfinite(p), axis=1)]
        lo, hi = p.min(0), p.max(0)
        print(",".join("%.9g,%.9g" % (lo[k], hi[k]) for k in range(3)))


if __name__ == "__main__":
    sys.exit(main())

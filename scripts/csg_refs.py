#!/usr/bin/env python3
"""csg_refs.py - the booleans of a scene computed by a geometry kernel
(manifold3d), written back as a scene of plain meshes that glref can draw.

    csg_refs.py SCENE.sdl EXPORT.obj OUT_DIR

EXPORT.obj is `tiler export SCENE.sdl -o EXPORT.obj`: the scene's shapes as
tiler tessellates them, in world coordinates, with the booleans as `#
boolean` comments. Every leaf becomes a manifold (corners welded by
position), each boolean is evaluated exactly by Manifold, and the result's
triangles are split by the leaf they came from (Manifold's run ids) into
OUT_DIR/NAME.leafI.obj, with the leaf's normals and texture coordinates
interpolated over the kernel's new vertices (reversed on the surfaces of
subtracted leaves, which bound the result from inside). Under `shading
flat` every corner of a result triangle gets the normal of its source
triangle's provoking (last) corner, as tiler shades that triangle.

OUT_DIR/NAME.sdl is the scene itself with each boolean keyword removed and
each leaf's shape statement replaced by `push identityAffine mesh
NAME.leafI.obj pop`: the leaf's material, texture and the rest of the scene
stay as written. The rewrite works on lines: each leaf's statement must
stand alone on its line of the scene file (as in tests/scenes/csg/), and
booleans may not come from a `def`.
"""

import os
import re
import sys

import numpy as np
import manifold3d as m3d


def parse_export(path):
    v, vt, vn = [], [], []
    shapes, booleans, shading = {}, [], "gouraud"
    cur = None
    with open(path) as f:
        for line in f:
            if line.startswith("# shading "):
                shading = line.split()[2]
            elif line.startswith("# boolean "):
                booleans.append(line.split(None, 3)[3].strip())
            elif line.startswith("# shape "):
                parts = line.split()
                if "left out" in line:
                    cur = None
                    continue
                cur = {"index": int(parts[2]), "origin": parts[3],
                       "keyword": parts[4], "faces": []}
                shapes[cur["index"]] = cur
            elif line.startswith("v "):
                v.append([float(x) for x in line.split()[1:4]])
            elif line.startswith("vt "):
                vt.append([float(x) for x in line.split()[1:3]])
            elif line.startswith("vn "):
                vn.append([float(x) for x in line.split()[1:4]])
            elif line.startswith("f "):
                corners = [tuple(int(i) - 1 for i in c.split("/"))
                           for c in line.split()[1:]]
                cur["faces"].append(corners)
    return (np.array(v, np.float64), np.array(vt, np.float64),
            np.array(vn, np.float64), shapes, booleans, shading)


def parse_expr(text):
    """`difference(0, union(1, 2))` -> ('difference', 0, ('union', 1, 2))."""
    tokens = re.findall(r"[a-z]+|\d+|[(),]", text)
    pos = 0

    def expr():
        nonlocal pos
        t = tokens[pos]
        pos += 1
        if t.isdigit():
            return int(t)
        assert tokens[pos] == "("
        pos += 1
        a = expr()
        assert tokens[pos] == ","
        pos += 1
        b = expr()
        assert tokens[pos] == ")"
        pos += 1
        return (t, a, b)

    return expr()


def polarities(e, neg=False, out=None):
    out = {} if out is None else out
    if isinstance(e, int):
        out[e] = neg
    else:
        op, a, b = e
        polarities(a, neg, out)
        polarities(b, neg ^ (op == "difference"), out)
    return out


def leaf_manifold(shape, v, vt, vn, flat):
    faces = shape["faces"]
    props = np.zeros((3 * len(faces), 8), np.float32)
    for k, f in enumerate(faces):
        provoking = vn[f[2][2]]
        for c in range(3):
            vi, ti, ni = f[c]
            n = provoking if flat else vn[ni]
            props[3 * k + c, 0:3] = v[vi]
            props[3 * k + c, 3:6] = n
            props[3 * k + c, 6:8] = vt[ti]
    tris = np.arange(3 * len(faces), dtype=np.uint32).reshape(-1, 3)
    mesh = m3d.Mesh(vert_properties=props, tri_verts=tris).merge()
    man = m3d.Manifold(mesh)
    if man.status() != m3d.Error.NoError:
        sys.exit(f"csg_refs.py: shape {shape['index']} ({shape['keyword']}, "
                 f"{shape['origin']}) is not a manifold: {man.status()}")
    return man.as_original()


def evaluate(e, leaves):
    if isinstance(e, int):
        return leaves[e]
    op, a, b = e
    x, y = evaluate(a, leaves), evaluate(b, leaves)
    return {"union": x + y, "intersection": x ^ y, "difference": x - y}[op]


def write_leaf_obj(path, props, tris, negate):
    with open(path, "w") as f:
        f.write("# a boolean's result, the triangles of one leaf (csg_refs.py)\n")
        for t in tris:
            for i in t:
                p = props[i]
                n = -p[3:6] if negate else p[3:6]
                f.write("v %.9g %.9g %.9g\n" % tuple(p[0:3]))
                f.write("vn %.9g %.9g %.9g\n" % tuple(n))
                f.write("vt %.9g %.9g\n" % tuple(p[6:8]))
        for k in range(len(tris)):
            a, b, c = 3 * k + 1, 3 * k + 2, 3 * k + 3
            f.write(f"f {a}/{a}/{a} {b}/{b}/{b} {c}/{c}/{c}\n")


def main():
    if len(sys.argv) != 4:
        sys.exit(__doc__)
    scene_path, export_path, out_dir = sys.argv[1:]
    name = os.path.splitext(os.path.basename(scene_path))[0]
    v, vt, vn, shapes, booleans, shading = parse_export(export_path)
    flat = shading == "flat"
    replace = {}  # scene line -> (keyword, replacement)
    for text in booleans:
        e = parse_expr(text)
        pol = polarities(e)
        leaves, ids = {}, {}
        for s in pol:
            leaves[s] = leaf_manifold(shapes[s], v, vt, vn, flat)
            ids[leaves[s].original_id()] = s
        result = evaluate(e, leaves).to_mesh()
        props = np.asarray(result.vert_properties)
        tri = np.asarray(result.tri_verts)
        run_index = np.asarray(result.run_index)
        run_id = np.asarray(result.run_original_id)
        by_leaf = {s: [] for s in pol}
        for r in range(len(run_id)):
            s = ids[int(run_id[r])]
            by_leaf[s].extend(tri[run_index[r] // 3:run_index[r + 1] // 3])
        for s, ts in by_leaf.items():
            sh = shapes[s]
            line = int(sh["origin"].rsplit(":", 1)[1])
            if line in replace:
                sys.exit(f"csg_refs.py: two leaves on line {line}: put each on its own line")
            if ts:
                obj = f"{name}.leaf{s}.obj"
                write_leaf_obj(os.path.join(out_dir, obj), props, ts, pol[s])
                replace[line] = (sh["keyword"], f"push identityAffine mesh {obj} pop")
            else:
                replace[line] = (sh["keyword"], "")
            print(f"{name}: leaf {s} ({sh['keyword']}): {len(ts)} triangles"
                  f"{' (subtracted)' if pol[s] else ''}", file=sys.stderr)
    with open(scene_path, encoding="latin-1") as f:
        lines = f.read().split("\n")
    out = []
    for k, text in enumerate(lines, start=1):
        code, bang, comment = text.partition("!")
        code = re.sub(r"\b(union|intersection|difference)\b", "", code)
        if k in replace:
            kw, new = replace[k]
            # the keyword and, for taperedCylinder and mesh, its argument
            arg = r"\s+\S+" if kw in ("taperedCylinder", "mesh") else ""
            code, n = re.subn(r"\b" + re.escape(kw) + r"\b" + arg, new, code, count=1)
            if n != 1:
                sys.exit(f"csg_refs.py: {scene_path}:{k}: no '{kw}' to replace")
        out.append(code + bang + comment)
    with open(os.path.join(out_dir, f"{name}.sdl"), "w", encoding="latin-1") as f:
        f.write("\n".join(out))


if __name__ == "__main__":
    main()

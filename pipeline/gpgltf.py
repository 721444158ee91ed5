"""An OBJ sequence (ghost-render --obj) as one animated glTF 2.0 .glb file.

Each "o BODY" group of a frame becomes one node.  A box (eight corners in
ghost-render's order: x from bit 0, y from bit 1, z from bit 2) gives its
centre, sides and rotation back exactly; any other group is taken as a
sphere about the mean of its vertices.  The nodes are animated with one
translation and one rotation channel each; times come from the "step N"
in each file's first comment line (at the toolkit's 0.01 s a step, or the
"dt X" given there).  ghost-render --gltf writes the same layout straight
from a simulation.
"""

import json
import math
import re
import struct

DEFAULT_DT = 0.01


class GltfError(Exception):
    pass


def read_frame(path):
    """(step, dt, [(body, [vertex xyz...])]) of one OBJ file."""
    step, dt, groups = None, None, []
    with open(path, encoding="utf-8", errors="replace") as f:
        for line in f:
            if line.startswith("#") and step is None:
                m = re.search(r"\bstep (\d+)", line)
                step = int(m.group(1)) if m else None
                m = re.search(r"\bdt ([0-9.eE+-]+)", line)
                dt = float(m.group(1)) if m else None
            elif line.startswith("o "):
                groups.append((line[2:].strip(), []))
            elif line.startswith("v "):
                if not groups:
                    groups.append(("body", []))
                try:
                    groups[-1][1].append(tuple(float(w) for w in line.split()[1:4]))
                except ValueError:
                    raise GltfError("%s: bad vertex line %r" % (path, line.strip()))
    return step, dt, groups


def _sub(a, b):
    return (a[0] - b[0], a[1] - b[1], a[2] - b[2])


def _norm(a):
    return math.sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2])


def _quaternion(x, y, z):
    """x y z w of the rotation whose matrix has columns x, y, z (unit vectors)."""
    m00, m10, m20 = x
    m01, m11, m21 = y
    m02, m12, m22 = z
    trace = m00 + m11 + m22
    if trace > 0:
        s = 0.5 / math.sqrt(trace + 1.0)
        q = ((m21 - m12) * s, (m02 - m20) * s, (m10 - m01) * s, 0.25 / s)
    elif m00 > m11 and m00 > m22:
        s = 2.0 * math.sqrt(1.0 + m00 - m11 - m22)
        q = (0.25 * s, (m01 + m10) / s, (m02 + m20) / s, (m21 - m12) / s)
    elif m11 > m22:
        s = 2.0 * math.sqrt(1.0 + m11 - m00 - m22)
        q = ((m01 + m10) / s, 0.25 * s, (m12 + m21) / s, (m02 - m20) / s)
    else:
        s = 2.0 * math.sqrt(1.0 + m22 - m00 - m11)
        q = ((m02 + m20) / s, (m12 + m21) / s, 0.25 * s, (m10 - m01) / s)
    n = math.sqrt(sum(c * c for c in q)) or 1.0
    return tuple(c / n for c in q)


def body_pose(vertices):
    """("box" or "sphere", sizes, translation, rotation xyzw) of one group."""
    count = len(vertices)
    centre = tuple(sum(v[k] for v in vertices) / count for k in range(3))
    if count == 8:
        axes = [_sub(vertices[1], vertices[0]), _sub(vertices[2], vertices[0]), _sub(vertices[4], vertices[0])]
        sizes = [_norm(a) for a in axes]
        if min(sizes) > 0:
            unit = [tuple(c / s for c in a) for a, s in zip(axes, sizes)]
            return "box", sizes, centre, _quaternion(*unit)
    radius = max(_norm(_sub(v, centre)) for v in vertices)
    return "sphere", [radius] * 3, centre, (0.0, 0.0, 0.0, 1.0)


def _box_mesh():
    pos, nor, idx = [], [], []
    for axis in range(3):
        for sign in (1, -1):
            u, v = (axis + 1) % 3, (axis + 2) % 3
            base = len(pos) // 3
            for cu, cv in ((-1, -1), (1, -1), (1, 1), (-1, 1)):
                p = [0.0, 0.0, 0.0]
                p[axis], p[u], p[v] = 0.5 * sign, 0.5 * cu, 0.5 * cv
                n = [0.0, 0.0, 0.0]
                n[axis] = float(sign)
                pos += p
                nor += n
            idx += ([base, base + 1, base + 2, base, base + 2, base + 3] if sign > 0 else
                    [base, base + 2, base + 1, base, base + 3, base + 2])
    return pos, nor, idx


def _sphere_mesh(rings=8, segments=12):
    pos, idx = [], []
    for r in range(rings + 1):
        theta = math.pi * r / rings
        for s in range(segments + 1):
            phi = 2 * math.pi * s / segments
            pos += [math.sin(theta) * math.cos(phi), math.cos(theta), math.sin(theta) * math.sin(phi)]
    for r in range(rings):
        for s in range(segments):
            a, b = r * (segments + 1) + s, (r + 1) * (segments + 1) + s
            idx += [a, a + 1, b, b, a + 1, b + 1]
    return pos, list(pos), idx


def glb(frames, name="motion"):
    """The .glb bytes of frames: a list of (time, [(body, kind, sizes, t, r)])."""
    if not frames:
        raise GltfError("no frames to export")
    bodies = [b[0] for b in frames[0][1]]
    binary = bytearray()
    views, accessors = [], []

    def add(values, fmt, component, type_, count, minmax=False, target=None):
        while len(binary) % 4:
            binary.append(0)
        offset = len(binary)
        binary.extend(struct.pack("<%d%s" % (len(values), fmt), *values))
        view = {"buffer": 0, "byteOffset": offset, "byteLength": len(binary) - offset}
        if target:
            view["target"] = target
        views.append(view)
        acc = {"bufferView": len(views) - 1, "componentType": component, "count": count, "type": type_}
        if minmax:
            width = {"SCALAR": 1, "VEC3": 3, "VEC4": 4}[type_]
            acc["min"] = [min(values[k::width]) for k in range(width)]
            acc["max"] = [max(values[k::width]) for k in range(width)]
        accessors.append(acc)
        return len(accessors) - 1

    meshes_by_kind = {}
    for kind, (pos, nor, idx) in (("box", _box_mesh()), ("sphere", _sphere_mesh())):
        p = add(pos, "f", 5126, "VEC3", len(pos) // 3, True, 34962)
        n = add(nor, "f", 5126, "VEC3", len(nor) // 3, False, 34962)
        i = add(idx, "H", 5123, "SCALAR", len(idx), False, 34963)
        meshes_by_kind[kind] = {"attributes": {"POSITION": p, "NORMAL": n}, "indices": i}
    t0 = frames[0][0]
    times = add([t - t0 for t, _ in frames], "f", 5126, "SCALAR", len(frames), True)
    nodes, meshes, samplers, channels = [], [], [], []
    for b, body in enumerate(bodies):
        track = []
        for t, entries in frames:
            if b >= len(entries) or entries[b][0] != body:
                raise GltfError("frames at %g s and %g s have different bodies" % (t0, t))
            track.append(entries[b])
        kind, sizes = track[0][1], track[0][2]
        meshes.append({"name": body, "primitives": [dict(meshes_by_kind[kind])]})
        tr = add([c for e in track for c in e[3]], "f", 5126, "VEC3", len(track), True)
        ro = add([c for e in track for c in e[4]], "f", 5126, "VEC4", len(track))
        nodes.append({"name": body, "mesh": len(meshes) - 1, "scale": list(sizes),
                      "translation": list(track[0][3]), "rotation": list(track[0][4])})
        for acc, path in ((tr, "translation"), (ro, "rotation")):
            samplers.append({"input": times, "output": acc, "interpolation": "LINEAR"})
            channels.append({"sampler": len(samplers) - 1, "target": {"node": b, "path": path}})
    while len(binary) % 4:
        binary.append(0)
    doc = {"asset": {"version": "2.0", "generator": "pcp (gp toolkit)"}, "scene": 0,
           "scenes": [{"name": name, "nodes": list(range(len(nodes)))}], "nodes": nodes,
           "meshes": meshes, "animations": [{"name": name, "samplers": samplers, "channels": channels}],
           "accessors": accessors, "bufferViews": views, "buffers": [{"byteLength": len(binary)}]}
    text = json.dumps(doc, separators=(",", ":")).encode("utf-8")
    text += b" " * (-len(text) % 4)
    total = 12 + 8 + len(text) + 8 + len(binary)
    return (struct.pack("<4sII", b"glTF", 2, total) + struct.pack("<I4s", len(text), b"JSON") + text
            + struct.pack("<I4s", len(binary), b"BIN\0") + bytes(binary))


def obj_sequence_to_glb(paths, name="motion"):
    frames = []
    for number, path in enumerate(paths):
        step, dt, groups = read_frame(path)
        if not groups:
            raise GltfError("%s has no bodies" % path)
        t = (step if step is not None else number) * (dt or DEFAULT_DT)
        frames.append((t, [(body,) + body_pose(vertices) for body, vertices in groups]))
    return glb(frames, name)

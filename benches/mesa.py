#!/usr/bin/env python3
"""Mesa's software z-buffer (llvmpipe) drawing an OBJ: the frame bspaint is measured against.

The same camera conventions as bspaint (gluLookAt, gluPerspective, y up), every triangle
depth-tested into a W x H framebuffer, then read back to memory, as bspaint's pictures end
in memory. The mesh is uploaded once; a frame is a clear, one draw call, a finish and the
read-back. Prints `frames=N min_ms=.. median_ms=..` like `bspaint render --repeat`.

Needs `pip install moderngl numpy` and Mesa's EGL (`libegl1`, `libgl1-mesa-dri`). Run it
alternating with bspaint on the same machine, as `benches/mesa-ratio.sh` does:

    bspaint export bunny -o bunny.obj
    python3 benches/mesa.py bunny.obj --eye 0,5,14 --target 0,4.5,0 --size 1280x720
"""

import argparse
import math
import statistics
import sys
import time

import moderngl
import numpy as np


def triples(text):
    values = [float(v) for v in text.split(",")]
    if len(values) != 3:
        raise argparse.ArgumentTypeError(f"{text!r}: expected X,Y,Z")
    return np.array(values)


def size(text):
    w, _, h = text.partition("x")
    return int(w), int(h)


def load_triangles(path):
    """The OBJ's faces fanned into triangles, as one float32 array of positions."""
    vertices, triangles = [], []
    with open(path, encoding="utf-8") as obj:
        for line in obj:
            parts = line.split()
            if not parts:
                continue
            if parts[0] == "v":
                vertices.append([float(v) for v in parts[1:4]])
            elif parts[0] == "f":
                index = [int(p.split("/")[0]) for p in parts[1:]]
                index = [i - 1 if i > 0 else len(vertices) + i for i in index]
                for k in range(1, len(index) - 1):
                    triangles.append([index[0], index[k], index[k + 1]])
    vertices = np.array(vertices, dtype="f4")
    return vertices[np.array(triangles, dtype="i4").reshape(-1)]


def look_at(eye, target, up):
    f = target - eye
    f /= np.linalg.norm(f)
    s = np.cross(f, up)
    s /= np.linalg.norm(s)
    u = np.cross(s, f)
    m = np.identity(4)
    m[0, :3], m[1, :3], m[2, :3] = s, u, -f
    m[:3, 3] = -m[:3, :3] @ eye
    return m


def perspective(fov_y, aspect, near, far):
    f = 1.0 / math.tan(math.radians(fov_y) / 2.0)
    m = np.zeros((4, 4))
    m[0, 0], m[1, 1] = f / aspect, f
    m[2, 2], m[2, 3] = (far + near) / (near - far), 2.0 * far * near / (near - far)
    m[3, 2] = -1.0
    return m


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("obj")
    parser.add_argument("--eye", type=triples, required=True)
    parser.add_argument("--target", type=triples, required=True)
    parser.add_argument("--up", type=triples, default=np.array([0.0, 1.0, 0.0]))
    parser.add_argument("--fov", type=float, default=45.0)
    parser.add_argument("--size", type=size, default=(1280, 720))
    parser.add_argument("--near", type=float, default=0.1)
    parser.add_argument("--far", type=float, default=1000.0)
    parser.add_argument("--repeat", type=int, default=60)
    parser.add_argument("--png", help="write the last frame here (needs no extra module)")
    args = parser.parse_args()

    width, height = args.size
    ctx = moderngl.create_standalone_context(backend="egl")
    program = ctx.program(
        vertex_shader="""
            #version 330
            uniform mat4 mvp;
            in vec3 position;
            flat out vec3 colour;
            void main() {
                gl_Position = mvp * vec4(position, 1.0);
                colour = vec3(0.6 + 0.4 * fract(float(gl_VertexID / 3) * 0.618));
            }""",
        fragment_shader="""
            #version 330
            flat in vec3 colour;
            out vec4 out_colour;
            void main() { out_colour = vec4(colour, 1.0); }""",
    )
    triangles = load_triangles(args.obj)
    mvp = perspective(args.fov, width / height, args.near, args.far) @ look_at(
        args.eye, args.target, args.up
    )
    program["mvp"].write(mvp.T.astype("f4").tobytes())
    vao = ctx.vertex_array(program, [(ctx.buffer(triangles.tobytes()), "3f", "position")])
    fbo = ctx.simple_framebuffer((width, height))
    fbo.use()
    ctx.enable(moderngl.DEPTH_TEST)
    pixels = bytearray(width * height * 4)
    times = []
    for _ in range(max(args.repeat, 1)):
        start = time.perf_counter()
        fbo.clear(1.0, 1.0, 1.0, 1.0, depth=1.0)
        vao.render(moderngl.TRIANGLES)
        fbo.read_into(pixels, components=4)
        times.append(time.perf_counter() - start)
    print(
        f"renderer={ctx.info['GL_RENDERER'].replace(' ', '_')} triangles={len(triangles) // 3} "
        f"frames={len(times)} min_ms={min(times) * 1e3:.3f} "
        f"median_ms={statistics.median(times) * 1e3:.3f}"
    )
    if args.png:
        write_png(args.png, width, height, pixels)


def write_png(path, width, height, rgba):
    """A minimal PNG writer (rows flipped: GL reads bottom up)."""
    import struct
    import zlib

    rows = [rgba[(height - 1 - y) * width * 4 : (height - y) * width * 4] for y in range(height)]
    raw = b"".join(b"\x00" + bytes(r) for r in rows)

    def chunk(kind, data):
        body = kind + data
        return struct.pack(">I", len(data)) + body + struct.pack(">I", zlib.crc32(body))

    header = struct.pack(">IIBBBBB", width, height, 8, 6, 0, 0, 0)
    with open(path, "wb") as out:
        out.write(b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", header))
        out.write(chunk(b"IDAT", zlib.compress(raw)) + chunk(b"IEND", b""))


if __name__ == "__main__":
    sys.exit(main())

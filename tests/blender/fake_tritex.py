"""A stand-in ``tritex`` executable that offers ``tritex bake``, for the add-on's BAKE path
while the real command may not exist: it checks the arguments the add-on sends, writes
progress lines like tritex's, and writes ``--image-only``: a PNG of ``--size`` pixels
(default 64). A source without UVs fails the way tritex fails: one sentence
on stderr, exit status 2.

Run as ``python fake_tritex.py COMMAND ...``; the tests wrap it in an executable script.
"""

import sys


def glb_json(path) -> dict:
    """The JSON chunk of a .glb."""
    import json
    import struct

    data = open(path, "rb").read()
    (length,) = struct.unpack("<I", data[12:16])
    return json.loads(data[20:20 + length])


def main(argv):
    if argv[0] != "bake":
        print(f"tritex: the stand-in has no '{argv[0]}' command", file=sys.stderr)
        return 2
    if argv[1:] == ["--help"]:
        print("usage: tritex bake MESH --image-only OUT.png [--uv existing|auto] [--size N] "
              "[--tiles T] [--seed N]")
        return 0
    import argparse

    parser = argparse.ArgumentParser()
    parser.add_argument("mesh")
    parser.add_argument("--image-only", required=True)
    parser.add_argument("--uv", choices=["existing"], required=True)
    for flag in ("--size", "--tiles", "--seed"):
        parser.add_argument(flag)
    args = parser.parse_args(argv[1:])
    import numpy as np
    from PIL import Image

    print("tritex: stage start load loading", file=sys.stderr, flush=True)
    if not all("TEXCOORD_0" in prim["attributes"] for mesh in glb_json(args.mesh)["meshes"]
               for prim in mesh["primitives"]):
        print(f"tritex: mesh '{args.mesh}' has no UV map; unwrap it or use --uv auto",
              file=sys.stderr)
        return 2
    print("tritex: stage end load 0.01", file=sys.stderr, flush=True)
    size = int(args.size or 64)
    ramp = np.linspace(0, 255, size, dtype=np.uint8)
    pixels = np.stack(np.broadcast_arrays(ramp[None, :], ramp[:, None], 128), axis=-1)
    Image.fromarray(pixels.astype(np.uint8)).save(args.image_only)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))

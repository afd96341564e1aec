"""The ``tritex`` command line: parse, call the API, print. No logic of its own.

Each subcommand lives in a ``_cmd_*`` function registered in :data:`COMMANDS`; errors for bad
input (:class:`tritex.TritexError`) become one sentence on stderr and exit status 2.
"""

from __future__ import annotations

import argparse
import sys

from ._version import __version__
from .commands import library_default
from .errors import TritexError


def _add_texture_mesh(sub):
    from .surface import texture_mesh

    p = sub.add_parser(
        "texture-mesh",
        help="lay a near-equilateral texture mesh over a surface and write it as a mesh file",
    )
    p.add_argument("mesh", help="input mesh (OBJ, PLY, STL, OFF, glTF/GLB)")
    _add_size_options(p)
    p.add_argument("-o", "--output", required=True, help="output mesh file (.ply, .obj, ...)")
    p.add_argument("--report", help="write the input and texture_mesh report blocks here (JSON)")
    p.add_argument("--patches-render", metavar="OUT.png",
                   help="also tile the surface and write a picture of the patches (each in its "
                   "own colour, geodesic edges dark, two opposite views)")
    _add_seed(p, texture_mesh)
    _add_option_flag(p)
    p.set_defaults(run=_cmd_texture_mesh)


def _add_texture(sub):
    from .materials import MaterialMap
    from .pipeline import texture
    from .surface.uv.options import UV_METHODS, UVOptions

    def default(name):
        return library_default(texture, name)

    p = sub.add_parser("texture", help="texture a mesh and write a .glb (or OBJ)")
    p.add_argument("mesh", nargs="+",
                   help="input mesh (OBJ, PLY, STL, OFF, glTF/GLB); several, or a folder, "
                        "texture each into the folder -o names")
    p.add_argument("--jobs", type=int, help="processes for several meshes (default: all cores)")
    p.add_argument("--scheduler", metavar="tcp://HOST:PORT",
                   help="send one task per mesh to this Dask scheduler instead (pip install "
                        "'tritex[cluster]'); see docs/cluster.md")
    p.add_argument("--gather", action="store_true",
                   help="with --scheduler: workers send the files back for this machine to "
                        "write (default: they write to -o, a folder they all see)")
    _add_size_options(p)
    p.add_argument("-o", "--output", required=True,
                   help="output .glb (or .obj); a folder for several meshes")
    p.add_argument("--tiles",
                   help="worley, perlin, a preset (cells, scales, stone, cracks, fbm, turbulence, "
                        f"marble, lava) or a tile-set folder (default {default('tiles')})")
    p.add_argument("--conditions", type=int,
                   help=f"boundary-condition labels of generated tiles (default "
                        f"{default('conditions')})")
    p.add_argument("--uv", choices=UV_METHODS,
                   help="interior parameterisation of each patch (default "
                        f"{UVOptions().method}; the same as --option uv.method=...)")
    _add_option_flag(p)
    p.add_argument("--tile-size", type=int,
                   help=f"generated tile edge in pixels (default {default('tile_size')})")
    _add_seed(p, texture)
    p.add_argument("--render", help="also write a PNG contact sheet of four views and a close-up "
                                    "at one texel per pixel (with several meshes: any value, one "
                                    "NAME.png each)")
    p.add_argument("--report", help="also write the measured report, JSON (with several meshes: "
                                    "any value, one NAME.report.json each)")
    p.add_argument("--obj", action="store_true", help="also write OBJ + MTL + PNG beside the .glb")
    p.add_argument("--materials", metavar="NAME=PRESET,...",
                   help="node materials, each with its preset, e.g. forest=scales,ground=stone")
    p.add_argument("--material-map", metavar="colors|FILE.npy|RULE",
                   help="where materials go: the mesh's vertex colours, weights per vertex, or "
                        "a rule like 'ground: slope > 35 or height > 0.7; forest: else'")
    p.add_argument("--material-mode", dest="mode", choices=("random", "probability", "argmax"),
                   help="how a texture vertex draws its material (default "
                        f"{library_default(MaterialMap, 'mode')})")
    p.add_argument("--up", choices=("x", "y", "z"),
                   help="up axis for a rule's height and slope (default "
                        f"{library_default(MaterialMap, 'up')})")
    p.set_defaults(run=_cmd_texture)


def _cmd_texture(args) -> None:
    from .commands.texture import run_texture

    run_texture(args)


def _add_option_flag(p):
    p.add_argument("--option", action="append", metavar="KEY=VALUE",
                   help="set a stage knob by its dotted name, e.g. uv.mips.sweeps=80 (repeat "
                        "for several; `tritex options` lists them with their defaults)")


def _add_options(sub):
    p = sub.add_parser("options", help="list every stage knob that --option can set, with its "
                                       "default")
    p.add_argument("prefix", nargs="?", help="only the knobs whose names start with this, "
                                             "e.g. uv.mips")
    p.set_defaults(run=_cmd_options)


def _cmd_options(args) -> None:
    from .commands.options import run_options

    run_options(args)


def _add_seed(p, func):
    p.add_argument("--seed", type=int,
                   help=f"random seed (default {library_default(func, 'seed')})")


def _add_tile_set_options(p, func):
    """``--conditions``, ``--variants``, ``--tile-size``, ``--gutter`` of a tile-set maker."""
    from .tiles.limits import TILE_GUTTER_DEFAULT

    def default(name):
        return library_default(func, name)

    p.add_argument("--conditions", type=int,
                   help="boundary-condition labels n: n//2 oriented edges, +1 symmetric if odd "
                        f"(default {default('conditions')})")
    p.add_argument("--variants", type=int,
                   help=f"tiles per signature (default {default('variants')})")
    p.add_argument("--tile-size", type=int,
                   help=f"tile edge in pixels (default {default('tile_size')})")
    p.add_argument("--gutter", type=int,
                   help="gutter width in pixels (default "
                        f"{TILE_GUTTER_DEFAULT}, narrower for small tiles)")
    _add_seed(p, func)
    _add_option_flag(p)


def _add_size_options(p):
    from .pipeline import DEFAULT_SCALE

    size = p.add_mutually_exclusive_group()
    size.add_argument(
        "--scale", type=float,
        help=f"edge length as a fraction of the bounding-box diagonal (default {DEFAULT_SCALE})",
    )
    size.add_argument("--edge-length", type=float, help="edge length in mesh units")
    size.add_argument("--patches", type=int, help="target number of texture triangles")


def _cmd_texture_mesh(args) -> None:
    from .commands.texture_mesh import run_texture_mesh

    run_texture_mesh(args)


def _add_tiles(sub):
    from .tiles import generate_tileset
    from .tiles.exemplar_materials import material_tiles

    p = sub.add_parser(
        "tiles",
        help="generate a procedural tile set (Worley or Perlin) with its atlas and pictures",
    )
    p.add_argument("--kind", choices=["worley", "perlin"], help="field (default: the preset's)")
    p.add_argument("--preset", help="cells, scales, stone, cracks (worley); fbm, turbulence, "
                   "marble, lava (perlin)")
    p.add_argument("--materials", help="node materials: a count, names, name=PRESET,... or "
                   "name=PHOTO.png,... (a photo per material: conditions default "
                   f"{library_default(material_tiles, 'conditions')})")
    _add_tile_set_options(p, generate_tileset)
    p.add_argument("--density", type=float, help="worley: cells per tile")
    p.add_argument("--octaves", type=int, help="perlin: octaves")
    p.add_argument("--frequency", type=int, help="perlin: lattice subdivisions per tile edge")
    p.add_argument("--ramp", help="colour ramp, '#rrggbb,#rrggbb,...'")
    p.add_argument("--from-image", metavar="PHOTO",
                   help="build the tiles from this photo (edge regions and graph-cut interiors)")
    p.add_argument("--from-template", metavar="PAINTED.png",
                   help="check (and with --fix, repair) a painted `tritex template` atlas")
    p.add_argument("--manifest", metavar="DIR/tileset.json",
                   help="with --from-template: the template's tileset.json")
    p.add_argument("--fix", action="store_true",
                   help="with --from-template: blend disagreeing strips towards the shared strip")
    p.add_argument("-o", "--output", required=True, help="output folder")
    p.set_defaults(run=_cmd_tiles)


def _cmd_tiles(args) -> None:
    from .commands.tiles import run_tiles

    run_tiles(args)


def _add_template(sub):
    from .tiles.template import make_template

    p = sub.add_parser("template", help="write a paintable tile-set atlas and its guide overlay")
    p.add_argument("--from-image", metavar="PHOTO", help="pre-fill from this photo (default grey)")
    _add_tile_set_options(p, make_template)
    p.add_argument("-o", "--output", required=True, help="output folder")
    p.set_defaults(run=_cmd_template)


def _cmd_template(args) -> None:
    from .commands.template import run_template

    run_template(args)


def _add_view(sub):
    from .commands.view import DEFAULT_PORT
    from .viewer.screenshot import capture

    p = sub.add_parser("view", help="show .glb files in the web viewer (or screenshot them)")
    p.add_argument("files", nargs="+", metavar="FILE", help="one .glb, or two side by side")
    p.add_argument("--port", type=int,
                   help=f"port on 127.0.0.1 (default {DEFAULT_PORT}; 0: any free one)")
    p.add_argument("--no-browser", action="store_true", help="serve without opening a browser")
    p.add_argument("--screenshot", metavar="OUT.png",
                   help="render the page in headless Chromium, write the PNG and exit")
    p.add_argument("--report", action="append", metavar="R.json",
                   help="report to show beside the k-th file (default FILE's .report.json)")
    p.add_argument("--show", help="toggles on: comma-separated texture, boundaries, wireframe, "
                                  "patches, mip (default texture)")
    p.add_argument("--view", metavar="X,Y,Z", help="camera direction (default 1,0.3,0.45)")
    size = f"{library_default(capture, 'width')}x{library_default(capture, 'height')}"
    p.add_argument("--size", help=f"screenshot size, WIDTHxHEIGHT (default {size})")
    p.set_defaults(run=_cmd_view)


def _cmd_view(args) -> None:
    from .commands.view import run_view

    run_view(args)


def _add_blender_addon(sub):
    p = sub.add_parser("blender-addon",
                       help="write the Blender add-on (a .zip to install from Blender's "
                            "preferences)")
    p.add_argument("-o", "--output", required=True, help="output .zip")
    p.set_defaults(run=_cmd_blender_addon)


def _cmd_blender_addon(args) -> None:
    from .commands.blender_addon import run_blender_addon

    run_blender_addon(args)


def _add_bake(sub):
    from .bake import BakeOptions
    from .bake.options import UV_MODES
    from .materials import MaterialMap
    from .pipeline import texture

    p = sub.add_parser("bake", help="paint the texture into the mesh's own UVs (or an automatic "
                                    "layout) and write the mesh back untouched")
    p.add_argument("mesh", help="input mesh with its UVs (.glb, .gltf, .obj)")
    p.add_argument("-o", "--output", help="output .glb (every glTF node, skin, morph target and "
                                          "animation kept) or .obj (+ .mtl, .png; OBJ input)")
    p.add_argument("--image-only", metavar="OUT.png", help="write the baked image (alone, or "
                                                           "with -o as well)")
    p.add_argument("--uv", choices=UV_MODES,
                   help="bake into the mesh's UVs or unwrap it with xatlas (default: existing "
                        "when the mesh has UVs, else auto)")
    p.add_argument("--size", type=int,
                   help=f"image edge in texels (default {BakeOptions.size})")
    p.add_argument("--padding", type=int,
                   help=f"texels of padding around every chart (default {BakeOptions.padding})")
    _add_size_options(p)
    # The options of `tritex texture` that decide the look.
    p.add_argument("--tiles", help="worley, perlin, a preset or a tile-set folder (default "
                                   f"{library_default(texture, 'tiles')})")
    p.add_argument("--conditions", type=int, help="boundary-condition labels of generated "
                   f"tiles (default {library_default(texture, 'conditions')})")
    p.add_argument("--tile-size", type=int, help="generated tile edge in pixels (default "
                                                 f"{library_default(texture, 'tile_size')})")
    _add_seed(p, texture)
    p.add_argument("--materials", metavar="NAME=PRESET,...",
                   help="node materials, each with its preset, e.g. forest=scales,ground=stone")
    p.add_argument("--material-map", metavar="colors|FILE.npy|RULE",
                   help="where materials go (as for `tritex texture`)")
    p.add_argument("--material-mode", dest="mode", choices=("random", "probability", "argmax"),
                   help="how a texture vertex draws its material (default "
                        f"{library_default(MaterialMap, 'mode')})")
    p.add_argument("--up", choices=("x", "y", "z"),
                   help=f"up axis for a rule (default {library_default(MaterialMap, 'up')})")
    p.add_argument("--render", help="also write a PNG contact sheet of the baked mesh")
    p.add_argument("--report", help="also write the measured report, JSON, with its bake block")
    p.set_defaults(run=_cmd_bake)


def _cmd_bake(args) -> None:
    from .commands.bake import run_bake

    run_bake(args)


# Subcommand registrars, in the order ``tritex --help`` lists them.
COMMANDS = [_add_texture, _add_bake, _add_texture_mesh, _add_tiles, _add_template, _add_view,
            _add_blender_addon, _add_options]


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="tritex",
        description="Texture any triangle mesh with a seamless, non-periodic pattern.",
    )
    parser.add_argument("--version", action="version", version=f"tritex {__version__}")
    parser.add_argument("-q", "--quiet", action="store_true", help="no progress display")
    sub = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")
    for register in COMMANDS:
        register(sub)
    for p in sub.choices.values():  # `tritex texture ... -q` works as well as `tritex -q texture`
        p.add_argument("-q", "--quiet", action="store_true", default=argparse.SUPPRESS,
                       help="no progress display")
    return parser


def main(argv=None) -> int:
    args = build_parser().parse_args(argv)
    try:
        args.run(args)
    except TritexError as exc:
        print(f"tritex: {exc}", file=sys.stderr)  # noqa: T201 - the CLI's one error line
        return getattr(exc, "exit_status", 2)
    except KeyboardInterrupt:
        print("tritex: interrupted", file=sys.stderr)  # noqa: T201
        return 130
    return 0


if __name__ == "__main__":
    sys.exit(main())

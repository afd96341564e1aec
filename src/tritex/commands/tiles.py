"""``tritex tiles``: make a tile set (procedural, from a photo, or from a painted template) and
the pictures that let a person judge it."""

from __future__ import annotations

import sys
from pathlib import Path

from ..errors import ParameterError
from . import given
from .options import options_from

PHOTO_SUFFIXES = (".png", ".jpg", ".jpeg")


def run_tiles(args) -> None:
    """Generate the set (procedural, ``--from-image``, a photo per material with
    ``--materials name=PHOTO.png,...``, or ``--from-template``), write
    ``tileset.json``, ``atlas.png``, ``contact.png`` and ``assembled.png`` into
    ``args.output``, and print one line per file."""
    from ..tiles import generate_tileset

    _check_sources(args)
    if args.from_template:
        from .template import run_from_template

        run_from_template(args)
        return
    materials = parse_materials(args.materials)
    if photo_materials(materials):
        from ..tiles.exemplar_materials import tileset_from_images

        extra = [f"--{n}" for n in ("kind", "preset", "density", "octaves", "frequency",
                                    "ramp") if getattr(args, n) is not None]
        if extra:
            raise ParameterError(f"parameter '{extra[0]}' - does not apply to tiles from a "
                                 "photo per material")

        tileset = tileset_from_images(materials, **tile_set_options(args))
    elif args.from_image:
        from ..tiles.exemplar import tileset_from_image

        tileset = tileset_from_image(args.from_image, **tile_set_options(args))
    else:
        tileset = generate_tileset(
            args.kind, args.preset, materials=materials, **tile_set_options(args),
            **given(args, "density", "octaves", "frequency", "ramp"),
        )
    write_tileset_folder(tileset, args)


def write_tileset_folder(tileset, args) -> None:
    """Save ``tileset`` with its contact and assembled sheets into ``args.output``; print the
    files written (and a summary on stderr unless ``--quiet``)."""
    from ..tiles.sheets import assembled, contact_sheet
    from ..tiles.tileset_io import write_png

    out = Path(args.output)
    written = [tileset.save(out)]
    write_png(out / "contact.png", contact_sheet(tileset))
    write_png(out / "assembled.png", assembled(tileset, **given(args, "seed")))
    written += [out / "atlas.png", out / "contact.png", out / "assembled.png"]
    if not args.quiet:
        sys.stderr.write(f"{len(tileset)} tiles ({tileset.conditions.count} conditions, "
                         f"{len(tileset.conditions.materials)} materials), atlas "
                         f"{tileset.atlas.shape[1]}x{tileset.atlas.shape[0]} px\n")
    for path in written:
        sys.stdout.write(f"{path}\n")


def tile_set_options(args) -> dict:
    """The tile-set options the user gave, for any of the tile-set makers, with the knobs its
    ``--option tiles.KEY=VALUE`` flags set."""
    return {**given(args, "conditions", "variants", "tile_size", "gutter", "seed"),
            "options": options_from(args).tiles}


def _check_sources(args) -> None:
    """Refuse options that do not go together."""
    if args.from_image and args.from_template:
        raise ParameterError("parameter '--from-image' - give either --from-image or "
                             "--from-template, not both")
    if bool(args.from_template) != bool(args.manifest):
        raise ParameterError("parameter '--manifest' - --from-template and --manifest go "
                             "together: give the painted PNG and the template's tileset.json")
    if args.fix and not args.from_template:
        raise ParameterError("parameter '--fix' - only applies with --from-template")
    procedural = [f"--{n}" for n in ("kind", "preset", "materials", "density", "octaves",
                                      "frequency", "ramp") if getattr(args, n) is not None]
    if procedural and (args.from_image or args.from_template):
        raise ParameterError(f"parameter '{procedural[0]}' - does not apply to tiles from a "
                             "photo or a template")


def photo_materials(materials) -> bool:
    """Whether parsed ``--materials`` name a photo per material (``name=FILE.png,...``).

    Raises
    ------
    ParameterError
        Some values are image files and others are not.
    """
    if not isinstance(materials, dict):
        return False
    photos = [Path(v).suffix.lower() in PHOTO_SUFFIXES for v in materials.values()]
    if any(photos) and not all(photos):
        raise ParameterError(
            f"parameter '--materials' - values {list(materials.values())} mix photos and "
            "presets: give an image file for every material, or a preset for every one"
        )
    return all(photos)


def parse_materials(text):
    """``None``, a count (``"2"``), names (``"a,b"``) or ``"name=preset,..."`` for
    :func:`tritex.tiles.generate_tileset`'s ``materials``."""
    if text is None:
        return None
    text = text.strip()
    if text.isdigit():
        return int(text)
    parts = [p.strip() for p in text.split(",") if p.strip()]
    if not parts:
        raise ParameterError(f"parameter '--materials' - value '{text}' names no material")
    if all("=" in p for p in parts):
        return {name.strip(): preset.strip() for name, preset in (p.split("=", 1) for p in parts)}
    if any("=" in p for p in parts):
        raise ParameterError(
            f"parameter '--materials' - value '{text}' mixes name=preset and bare names"
        )
    return parts

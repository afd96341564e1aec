"""``tritex template`` (a paintable atlas and its guide) and ``tritex tiles --from-template``
(check a painting, and repair it with ``--fix``)."""

from __future__ import annotations

import sys
from pathlib import Path

from ..errors import TileSetError


def run_template(args) -> None:
    """Write ``tileset.json``, ``atlas.png`` (pre-filled) and ``guide.png`` into
    ``args.output``; print one line per file."""
    from ..io_atomic import atomic_path
    from ..tiles.template import make_template
    from .tiles import tile_set_options

    ts, guide = make_template(photo=args.from_image, **tile_set_options(args))
    out = Path(args.output)
    written = [ts.save(out), out / "atlas.png"]
    from PIL import Image

    with atomic_path(out / "guide.png") as tmp:
        Image.fromarray(guide, mode="RGBA").save(tmp, format="PNG")
    written.append(out / "guide.png")
    if not args.quiet:
        sys.stderr.write(f"{len(ts)} tiles to paint ({ts.conditions.count} conditions); keep "
                         "the coloured bands of guide.png alike in every tile they mark\n")
    for path in written:
        sys.stdout.write(f"{path}\n")


def run_from_template(args) -> None:
    """Check ``args.from_template`` against ``args.manifest``; refuse a painting whose strips
    disagree unless ``args.fix``, which repairs it. Writes the tile set into ``args.output``
    with ``template_report.json``."""
    from ..io_atomic import write_json_atomic
    from ..tiles import load_tileset
    from ..tiles.template import check_painting, fix_painting, read_painting
    from .tiles import write_tileset_folder

    manifest = Path(args.manifest)
    folder = manifest.parent if manifest.name == "tileset.json" else manifest
    template = load_tileset(folder)
    painted = read_painting(args.from_template, template)
    report = check_painting(template, painted)
    worst = report.worst(3)
    if not report.ok and not args.fix:
        names = "; ".join(f"tile {p['tile_a']} edge {p['edge_a']} / tile {p['tile_b']} edge "
                          f"{p['edge_b']} (max {p['max']:.0f})" for p in worst)
        bad = sum(1 for p in report.pairs if p["max"] > 3.0 or p["mean"] > 0.5)
        raise TileSetError(f"the painting '{args.from_template}' disagrees on {bad} of "
                           f"{len(report.pairs)} edge pairs, worst {names}: paint those strips "
                           "alike or run again with --fix")
    ts = fix_painting(template, painted) if args.fix else template.__class__(
        **{**template.__dict__, "atlas": painted})
    after = check_painting(ts, ts.atlas)
    out = Path(args.output)
    write_json_atomic(out / "template_report.json", {
        "painting": str(args.from_template), "fixed": bool(args.fix),
        "before": {"ok": report.ok, "pairs": report.pairs},
        "after": {"ok": after.ok, "worst": after.worst(5)},
    })
    if not args.quiet:
        top = worst[0] if worst else {"max": 0.0}
        sys.stderr.write(f"{len(report.pairs)} edge pairs, worst max {top['max']:.1f}/255"
                         + (f"; fixed, now {after.worst(1)[0]['max']:.1f}/255" if args.fix
                            and after.pairs else "") + "\n")
    write_tileset_folder(ts, args)
    sys.stdout.write(f"{out / 'template_report.json'}\n")

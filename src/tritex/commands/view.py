"""``tritex view``: show one or two .glb files in the web viewer, or screenshot them headless."""

from __future__ import annotations

import json
import sys
from pathlib import Path

from ..errors import ParameterError

DEFAULT_PORT = 8000  # the CLI's own choice: the library's server takes any free port (0)

TOGGLES = ("texture", "boundaries", "wireframe", "patches", "mip")


def parse_size(text: str) -> tuple[int, int]:
    """``"1280x800"`` -> ``(1280, 800)``; each side in 64..4096."""
    try:
        w, h = (int(p) for p in text.lower().split("x"))
    except ValueError:
        raise ParameterError(
            f"parameter '--size' - value '{text}' is not WIDTHxHEIGHT (for example 1280x800)"
        ) from None
    for v in (w, h):
        if not 64 <= v <= 4096:
            raise ParameterError(
                f"parameter '--size' - value '{text}' is outside the range of 64-4096 per side"
            )
    return w, h


def parse_show(text: str | None) -> list[str] | None:
    """``"texture,boundaries"`` -> ``["texture", "boundaries"]``; None keeps the page's default."""
    if text is None:
        return None
    names = [n.strip() for n in text.split(",") if n.strip()]
    bad = [n for n in names if n not in TOGGLES]
    if bad:
        raise ParameterError(
            f"parameter '--show' - value '{bad[0]}' is not one of {', '.join(TOGGLES)}"
        )
    return names


def parse_view(text: str | None) -> str | None:
    """``"1,0.3,0.45"`` (a direction from the model to the camera, not zero) or None."""
    if text is None:
        return None
    try:
        xyz = [float(p) for p in text.split(",")]
    except ValueError:
        xyz = []
    if len(xyz) != 3 or not all(abs(v) < 1e9 for v in xyz) or not any(xyz):
        raise ParameterError(f"parameter '--view' - value '{text}' is not a non-zero X,Y,Z "
                             "direction (for example 1,0.3,0.45)")
    return ",".join(f"{v:g}" for v in xyz)


def load_models(files, reports):
    """The :class:`~tritex.viewer.ViewerModel` for each file: the k-th ``--report`` for the
    k-th file, else ``NAME.report.json`` beside it when there is one."""
    from ..viewer import ViewerModel, find_report

    if not 1 <= len(files) <= 2:
        raise ParameterError(f"parameter 'FILE' - {len(files)} files given: give one or two .glb")
    reports = list(reports or [])
    if len(reports) > len(files):
        raise ParameterError(
            f"parameter '--report' - {len(reports)} reports for {len(files)} files: "
            "give at most one per file"
        )
    models = []
    for k, name in enumerate(files):
        path = Path(name)
        if path.suffix.lower() != ".glb":
            raise ParameterError(f"parameter 'FILE' - value '{name}' must be a .glb file")
        if not path.is_file():
            raise ParameterError(f"parameter 'FILE' - value '{name}' does not exist")
        report_path = Path(reports[k]) if k < len(reports) else find_report(path)
        report = None
        if report_path is not None:
            try:
                report = json.loads(report_path.read_text())
            except (OSError, ValueError) as exc:
                raise ParameterError(
                    f"parameter '--report' - value '{report_path}' is not a readable JSON "
                    f"report ({exc})"
                ) from None
        models.append(ViewerModel(path, report))
    return models


def page_url(base: str, show, view=None) -> str:
    """The page's URL with its query: ``show=`` toggles, ``view=`` camera direction."""
    from urllib.parse import urlencode

    query = {}
    if show is not None:
        query["show"] = ",".join(show)
    if view is not None:
        query["view"] = view
    return base + ("?" + urlencode(query, safe=",") if query else "")


def run_view(args) -> None:
    """Run the subcommand with parsed ``args`` (see ``tritex view --help``)."""
    from ..viewer import ViewerServer

    models = load_models(args.files, args.report)
    show = parse_show(args.show)
    size = {}  # capture's own default unless --size is given
    if args.size is not None:
        size["width"], size["height"] = parse_size(args.size)
    view = parse_view(args.view)
    if args.port is not None and not 0 <= args.port <= 65535:
        raise ParameterError(f"parameter '--port' - value '{args.port}' is outside the range "
                             "of 0-65535")
    if args.screenshot:
        from ..io_atomic import atomic_path
        from ..viewer.screenshot import capture

        out = Path(args.screenshot)
        if out.suffix.lower() != ".png":
            raise ParameterError(f"parameter '--screenshot' - value '{args.screenshot}' must "
                                 "end in .png")
        with ViewerServer(models, port=args.port or 0) as server:
            result = capture(page_url(server.url, show, view), **size)
        with atomic_path(out) as tmp:
            tmp.write_bytes(result.png)
        for message in result.errors:
            print(f"tritex view: page: {message}", file=sys.stderr)  # noqa: T201
        if not args.quiet:
            print(out)  # noqa: T201
        if result.errors:
            from ..viewer import ViewerUnavailable

            raise ViewerUnavailable(f"the page reported {len(result.errors)} error(s); "
                                    f"screenshot written to {out} anyway")
        return

    server = ViewerServer(models, port=DEFAULT_PORT if args.port is None else args.port)
    url = page_url(server.url, show, view)
    print(f"tritex view: serving {', '.join(m.name for m in models)} at {url} "  # noqa: T201
          "(Ctrl-C to stop)", flush=True)
    if not args.no_browser:
        import webbrowser

        webbrowser.open(url)
    try:
        server.serve_forever()
    finally:
        server.close()

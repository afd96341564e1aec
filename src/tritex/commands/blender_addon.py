"""``tritex blender-addon``: write the Blender add-on as a zip to install from Blender."""

from __future__ import annotations

import sys
from pathlib import Path

from ..errors import ParameterError


def run_blender_addon(args) -> None:
    """Run the subcommand with parsed ``args`` (see ``tritex blender-addon --help``)."""
    from ..blender import write_addon

    out = Path(args.output)
    if out.suffix.lower() != ".zip":
        raise ParameterError(f"parameter '--output' - value '{args.output}' must end in .zip")
    write_addon(out)
    if not args.quiet:
        sys.stderr.write(f"wrote {out}: in Blender, Edit > Preferences > Add-ons (or Get "
                         "Extensions) > Install from Disk, then enable 'tritex'\n")

"""``tritex options``: every stage knob by its dotted name, with its default; and the
``--option KEY=VALUE`` flags of the other subcommands read into :class:`tritex.Options`."""

from __future__ import annotations

from ..options import Options, knob_values, parsed_options


def options_from(args) -> Options:
    """The :class:`~tritex.Options` that ``args``' ``--option`` pairs (and ``--uv``) set."""
    pairs = list(getattr(args, "option", None) or [])
    if getattr(args, "uv", None) is not None:
        pairs.append(f"uv.method={args.uv}")
    return parsed_options(pairs)


def run_options(args) -> None:
    """Print every knob as ``key = default``, those under ``args.prefix`` when given."""
    for key, value in knob_values(Options()).items():
        if not args.prefix or key.startswith(args.prefix):
            print(f"{key} = {value!r}")  # noqa: T201 - the command's output

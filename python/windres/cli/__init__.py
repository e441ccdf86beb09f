"""The `windres` command line. Each verb lives in its own module with a `register(subparsers)`
function; verbs are listed here so `windres --help` shows all of them, and each module imports its
heavy dependencies (torch, cflib) only when its verb runs."""

from __future__ import annotations

import argparse
import importlib
import importlib.util
import sys

import windres

# (module under windres.cli, in the order shown by --help)
VERB_MODULES = [
    "formation_cmd",
    "plan_cmd",
    "validate_cmd",
    "demo_cmd",
    "simulate_cmd",
    "train_cmd",
    "evaluate_predictor_cmd",
    "export_cmd",
    "import_cmd",
    "fly_cmd",
    "emulate_cmd",
    "experiment_cmd",
    "plot_cmd",
    "view_cmd",
]


class OneLineErrorParser(argparse.ArgumentParser):
    """Usage errors as one line naming the problem (and where to read more), not a usage dump."""

    def error(self, message):  # noqa: D401 - argparse API
        self.exit(2, f"{self.prog}: error: {message} (see {self.prog} --help)\n")


def build_parser() -> argparse.ArgumentParser:
    parser = OneLineErrorParser(
        prog="windres",
        description="Wind-aware formation transition planning for drone swarms.",
    )
    parser.add_argument("--version", action="version", version=f"windres {windres.__version__}")
    sub = parser.add_subparsers(dest="verb", metavar="VERB", parser_class=OneLineErrorParser)
    sub.required = True
    for name in VERB_MODULES:
        full = f"windres.cli.{name}"
        if importlib.util.find_spec(full) is None:
            continue
        importlib.import_module(full).register(sub)
    return parser


def main(argv: list[str] | None = None) -> int:
    from windres.errors import InputError, MissingExtraError

    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        code = args.run(args)
    except (InputError, MissingExtraError) as exc:
        print(f"windres {args.verb}: error: {exc}", file=sys.stderr)
        return 2
    except FileNotFoundError as exc:
        print(f"windres {args.verb}: error: file not found: {exc.filename}", file=sys.stderr)
        return 2
    except (ValueError, RuntimeError, OSError) as exc:
        # Errors raised by the C++ core name the drone and value; show them as one line.
        print(f"windres {args.verb}: error: {exc}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print(f"windres {args.verb}: interrupted", file=sys.stderr)
        return 130
    return int(code or 0)


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())

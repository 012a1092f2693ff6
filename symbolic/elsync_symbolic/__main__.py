"""`python -m elsync_symbolic {emit,verify} ...`: dispatches to the subcommand's `main`."""

import argparse
import importlib
import sys

SUBCOMMANDS = {
    "classify": "read an arm from its URDF and tell whether the paper's method applies",
    "emit": "generate the Rust model module and golden vectors (--check: compare only)",
    "verify": "check every claim of the paper and write the verdicts (--check: compare only)",
}


def main(argv: list[str]) -> int:
    parser = argparse.ArgumentParser(prog="python -m elsync_symbolic")
    sub = parser.add_subparsers(dest="command", required=True)
    for name, help_text in SUBCOMMANDS.items():
        sub.add_parser(name, help=help_text, add_help=False)
    args, rest = parser.parse_known_args(argv)
    name = f"elsync_symbolic.{args.command}"
    try:
        module = importlib.import_module(name)  # lazily: only the subcommand that runs
    except ModuleNotFoundError as e:
        if e.name != name:
            raise
        print(
            f"elsync_symbolic: subcommand {args.command!r} is not installed ({e})", file=sys.stderr
        )
        return 1
    return module.main(rest)


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))

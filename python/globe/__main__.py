"""`python3 -m globe batch ...`: the command-line entry of the Python package (the `globe` CLI
hands `globe batch` over to it)."""

import sys


def main(argv: list[str] | None = None) -> int:
    argv = sys.argv[1:] if argv is None else argv
    if not argv or argv[0] in ("-h", "--help"):
        print("usage: python3 -m globe batch (DIR | MANIFEST) -o OUT [options]\n"
              "       python3 -m globe batch --help\n"
              "The other commands are those of the `globe` CLI.")
        return 0 if argv else 2
    if argv[0] == "batch":
        from .batch import main as batch_main

        return batch_main(argv[1:])
    print(f"globe: error: unknown command {argv[0]!r}; python3 -m globe offers `batch` (the "
          f"other commands are those of the `globe` CLI)", file=sys.stderr)
    return 2


if __name__ == "__main__":
    sys.exit(main())

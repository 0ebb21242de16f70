"""Rewrites the absolute paths in results files written before the tools recorded relative
ones, by the rule the tools now follow (verification/common/result_paths.py): for results
that cannot be regenerated here because their raw outputs (time series, snapshots) are not
committed. Only paths change; every number and the file's formatting stay.

    /usr/bin/python3 scripts/relativize-result-paths.py --root-was DIR [--output-root-was DIR]
                                                        FILE...
    /usr/bin/python3 -m verification.common.relativize_paths ...   (the same, from the root)

--root-was: the repository root on the machine that wrote the files (paths under it become
relative to it); --output-root-was: the output root they were written to, where that was
outside the repository (paths under it become relative to it). A JSON file is rewritten value
by value (result_paths.recorded_in) and written back in its own layout (indent 1 or 2, with or
without a final newline), refused when it is not in one of these; any other file (CSV,
Markdown, HTML, YAML) has every path starting with those roots rewritten in its text
(result_paths.recorded_text). Standard library only.
Exit status: 0 done, 2 a file that cannot be read or whose JSON layout is not recognised.
"""

import argparse
import json
import os
import sys

from verification.common import result_paths

JSON_LAYOUTS = [(indent, end) for indent in (1, 2) for end in ("", "\n")]


class UnknownLayout(Exception):
    pass


def relativized_json(text, root, output_root):
    doc = json.loads(text)
    for indent, end in JSON_LAYOUTS:
        if json.dumps(doc, indent=indent) + end == text:
            return json.dumps(result_paths.recorded_in(doc, root, output_root),
                              indent=indent) + end
    raise UnknownLayout("its JSON layout is not json.dumps' with indent 1 or 2")


def main(argv=None):
    ap = argparse.ArgumentParser(prog="relativize-result-paths.py",
                                 description=__doc__.split("\n\n")[0])
    ap.add_argument("files", nargs="+", metavar="FILE")
    ap.add_argument("--root-was", required=True,
                    help="the repository root on the machine that wrote the files")
    ap.add_argument("--output-root-was", help="their output root, if outside the repository")
    args = ap.parse_args(argv)
    for path in args.files:
        try:
            with open(path, encoding="utf-8", newline="") as f:    # line ends kept
                text = f.read()
            if path.endswith(".json"):
                new = relativized_json(text, args.root_was, args.output_root_was)
            else:
                new = result_paths.recorded_text(text, args.root_was, args.output_root_was)
        except (OSError, UnicodeDecodeError, json.JSONDecodeError, UnknownLayout) as err:
            print(f"relativize-result-paths.py: {path}: {err}", file=sys.stderr)
            return 2
        if new != text:
            with open(path + ".tmp", "w", encoding="utf-8", newline="") as f:
                f.write(new)
            os.replace(path + ".tmp", path)
            print(f"{path}: paths rewritten")
    return 0


if __name__ == "__main__":
    sys.exit(main())

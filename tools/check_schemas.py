#!/usr/bin/env python3
"""Check JSON documents that `ascent` wrote against the JSON Schemas in
schemas/ (draft 2020-12), with Python's `jsonschema` package.

    tools/check_schemas.py SCHEMA.schema.json DOCUMENT.json [DOCUMENT.json ...]

Each schema is first checked as a schema (Draft202012Validator.check_schema),
then every document against it. Exit 0 when all are valid; 1 with every
error printed (the document, the path in it, the message); 2 for a missing
`jsonschema` (pip install jsonschema). `tests/cli/schemas.rs` runs it on
the output of every command.
"""

import json
import sys


def main(argv):
    if len(argv) < 3:
        print(__doc__.strip(), file=sys.stderr)
        return 2
    try:
        from jsonschema import Draft202012Validator
    except ImportError:
        print("python3 has no jsonschema (pip install jsonschema)", file=sys.stderr)
        return 2
    with open(argv[1], encoding="utf-8") as f:
        schema = json.load(f)
    Draft202012Validator.check_schema(schema)
    validator = Draft202012Validator(schema)
    bad = 0
    for path in argv[2:]:
        with open(path, encoding="utf-8") as f:
            doc = json.load(f)
        for e in sorted(validator.iter_errors(doc), key=lambda e: list(e.absolute_path)):
            where = "".join(f"[{p}]" if isinstance(p, int) else f".{p}" for p in e.absolute_path) or "(top)"
            print(f"{path}: {where}: {e.message}")
            bad += 1
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))

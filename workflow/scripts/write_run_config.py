#!/usr/bin/env python3
"""Write one run configuration (JSON) atomically, after validating it against the tools' schema.

Usage: write_run_config.py --out results/<run>/<pop>/r<k>/config.json --doc '<json>' --schema config.schema.json
"""
import argparse
import json
import sys

import jsonschema

from wfutil import fail, write_json

PROG = "write_run_config"


def main():
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--out", required=True)
    ap.add_argument("--doc", required=True, help="the run configuration as a JSON string")
    ap.add_argument("--schema", required=True)
    a = ap.parse_args()
    try:
        doc = json.loads(a.doc)
    except ValueError as e:
        fail(PROG, f"--doc is not valid JSON: {e}", 2)
    with open(a.schema, encoding="utf-8") as f:
        schema = json.load(f)
    err = jsonschema.exceptions.best_match(jsonschema.Draft7Validator(schema).iter_errors(doc))
    if err is not None:
        key = ".".join(str(p) for p in err.absolute_path) or "(top level)"
        fail(PROG, f"{a.out}: key '{key}': {err.message}", 4)
    write_json(a.out, doc)
    print(f"{PROG}: wrote {a.out} (population {doc['population']}, seed {doc['seed']})")


if __name__ == "__main__":
    sys.exit(main())

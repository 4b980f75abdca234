#!/usr/bin/env python3
"""Checks that scenes/scene.schema.json agrees with the loader.

Every scene in scenes/ and every tests/data/schema/valid_*.json must validate;
every tests/data/schema/invalid_*.json must be rejected; loader_invalid_*.json are
schema-valid on purpose (what JSON Schema cannot express: geometry, param values) and
must validate. test_scene_json.cpp loads the same files with the C++ loader and expects
valid_* to load and invalid_* / loader_invalid_* to fail, so the two agree file by file.

Parsing is as strict as the loader's: duplicate keys, NaN, Infinity and overflowing
numbers (1e999) are errors. Needs the jsonschema package (pip install jsonschema).
Exit status 0 when everything agrees.
"""
import json
import math
import pathlib
import sys

try:
    import jsonschema
except ImportError:
    print("check_schema.py: the jsonschema package is missing (pip install jsonschema)")
    sys.exit(77)  # CTest's conventional "skipped"

ROOT = pathlib.Path(__file__).resolve().parents[4]


def strict_load(path):
    def no_duplicates(pairs):
        seen = {}
        for k, v in pairs:
            if k in seen:
                raise ValueError(f"duplicate key {k!r}")
            seen[k] = v
        return seen

    def finite(text):
        v = float(text)
        if not math.isfinite(v):
            raise ValueError(f"number {text} overflows")
        return v

    def reject(name):
        raise ValueError(f"{name} is not JSON")

    return json.loads(path.read_text(encoding="utf-8"), object_pairs_hook=no_duplicates,
                      parse_float=finite, parse_constant=reject)


def main():
    schema = json.loads((ROOT / "scenes/scene.schema.json").read_text())
    jsonschema.Draft202012Validator.check_schema(schema)
    validator = jsonschema.Draft202012Validator(schema)
    must_pass = [p for p in (ROOT / "scenes").rglob("*.json") if p.name != "scene.schema.json"]
    cases = ROOT / "tests/data/schema"
    must_pass += sorted(cases.glob("valid_*.json")) + sorted(cases.glob("loader_invalid_*.json"))
    must_fail = sorted(cases.glob("invalid_*.json"))
    passed = failed = 0
    for path in must_pass:
        errors = list(validator.iter_errors(strict_load(path)))
        if errors:
            failed += 1
            print(f"FAIL {path.relative_to(ROOT)}: should validate: {errors[0].message}")
        else:
            passed += 1
    for path in must_fail:
        try:
            doc = strict_load(path)
        except ValueError:
            passed += 1
            continue
        if validator.is_valid(doc):
            failed += 1
            print(f"FAIL {path.relative_to(ROOT)}: should be rejected by the schema")
        else:
            passed += 1
    print(f"{passed} passed, {failed} failed")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())

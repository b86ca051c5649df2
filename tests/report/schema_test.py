#!/usr/bin/python3
"""results.json against reports/results.schema.json (JSON Schema 2020-12), with Debian's
python3-jsonschema; and the schema rejects files a reader would misread. Exit 77
(skipped) without jsonschema. Usage: schema_test.py SCHEMA RESULTS..."""
import copy
import json
import sys

try:
    import jsonschema
except ImportError:
    print("SKIP: /usr/bin/python3 has no jsonschema (Debian package python3-jsonschema)")
    sys.exit(77)

schema = json.load(open(sys.argv[1]))
validator = jsonschema.Draft202012Validator(schema)
failures = 0
for path in sys.argv[2:]:
    results = json.load(open(path))
    errors = sorted(validator.iter_errors(results), key=lambda e: list(e.path))
    for e in errors[:5]:
        print(f"not ok - {path}: {list(e.path)}: {e.message[:200]}")
    if errors:
        failures += 1
    else:
        print(f"ok - {path} is valid")
    # Broken copies must be rejected.
    for what, mutate in [
        ("schema version 1", lambda r: r.update(schema_version=1)),
        ("no tallies", lambda r: r.pop("tallies")),
        ("a tally without self_hit", lambda r: r["tallies"][0]["outcomes"].pop("self_hit")),
        ("a negative count", lambda r: r["tallies"][0]["outcomes"].update(false_hit=-1)),
        ("a bad bucket key", lambda r: r["tallies"][0]["margin_buckets"][0].update(bucket="x")),
    ]:
        bad = copy.deepcopy(results)
        mutate(bad)
        if validator.is_valid(bad):
            print(f"not ok - the schema accepts {what}")
            failures += 1
        else:
            print(f"ok - the schema rejects {what}")
sys.exit(1 if failures else 0)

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
        ("schema version 2", lambda r: r.update(schema_version=2)),
        ("schema version 3", lambda r: r.update(schema_version=3)),
        ("schema version 4", lambda r: r.update(schema_version=4)),
        ("schema 4's kernel timings", lambda r: r["timings"].update(kernels=[{"kernel": "k", "ns_per_case": 1.0}])),
        ("schema 3's filter_decided", lambda r: r["oracle"][0].update(filter_decided=1)),
        ("an oracle stage that does not exist", lambda r: r["oracle"][0]["decided"].update(double_double=1)),
        ("an oracle stage count of zero", lambda r: r["oracle"][0]["rounded"].update(rational=0)),
        ("decided stages without rounded ones", lambda r: r["oracle"][0].pop("rounded")),
        ("no tallies", lambda r: r.pop("tallies")),
        ("a count of zero (schema 3 leaves them out)", lambda r: r["tallies"][0]["outcomes"].update(false_hit=0)),
        ("a negative count", lambda r: r["tallies"][0]["outcomes"].update(false_hit=-1)),
        ("an outcome that does not exist", lambda r: r["tallies"][0]["outcomes"].update(near_miss=1)),
        ("a bad bucket key", lambda r: next(iter(r["tallies"][0]["margin_buckets"].values()))[0].__setitem__(0, "x")),
        ("a run without counts", lambda r: next(iter(r["tallies"][0]["margin_buckets"].values())).append([3])),
        ("a ULP map's cells as digits", lambda r: r["ulp_maps"][0].update(runs="0" * 65536)),
        ("a ULP map's cells in schema 2's digits", lambda r: r["ulp_maps"][0].update(codes="0" * 65536)),
        ("more than 5 crash examples", lambda r: next(t for t in r["tallies"] if "crashes" in t)["crashes"].extend(
            [{"index": 10**9 + i, "failure": "f", "replay": "r"} for i in range(6)])),
        ("crash examples without their count", lambda r: next(t for t in r["tallies"] if "crashes" in t).pop("crashed")),
    ]:
        bad = copy.deepcopy(results)
        try:
            mutate(bad)
        except (IndexError, KeyError, StopIteration):  # the file has no such part (no ULP maps)
            print(f"ok - # SKIP {what}: {path} has nothing to break")
            continue
        if validator.is_valid(bad):
            print(f"not ok - the schema accepts {what}")
            failures += 1
        else:
            print(f"ok - the schema rejects {what}")
sys.exit(1 if failures else 0)

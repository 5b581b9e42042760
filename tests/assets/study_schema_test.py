#!/usr/bin/env python3
# SPDX-License-Identifier: GPL-3.0-or-later
"""The study file's JSON Schema (assets/study.schema.json), checked with python3-jsonschema.

    study_schema_test.py KOOPINV_BINARY SOURCE_DIR

1. The schema is a valid draft-07 schema, and has every field that the tables of
   docs/study-files.md list (## Fields, ## The report member).
2. It accepts every built-in study (assets/studies/*.json), every study file under examples/
   and every whole study among the ```json blocks of README.md and docs/*.md: a block whose
   object has a "plant" or a "cases" key (a study has a plant; a block without either is a
   fragment, such as {"kind": "ridge", "lambda": "gcv"}, and is skipped). koopinv accepts each
   of them too (koopinv run FILE --check), so the documented studies are real ones.
3. It is not vacuous: documents made wrong in one place (a misspelled key, a wrong type, a bad
   enum value, a number out of range, a missing field, ...) are refused by the schema, and by
   koopinv with exit code 2, so the two agree that they are wrong; documents made differently
   right (a "$schema" key, a case overriding one key of an object, a plant as a transfer
   function) are accepted by both.

Exit code 0 when everything holds, 1 otherwise, with one line per failure.
"""

import copy
import glob
import json
import os
import re
import subprocess
import sys
import tempfile

import jsonschema

koopinv, source = os.path.abspath(sys.argv[1]), os.path.abspath(sys.argv[2])
failures = []


def fail(message):
    failures.append(message)
    print("FAIL: " + message)


def koopinv_check(document, work):
    """koopinv's exit code and stderr on `document` (written to a file), run --check."""
    path = os.path.join(work, "study.json")
    with open(path, "w", encoding="utf-8") as f:
        json.dump(document, f, indent=2)
    env = dict(os.environ, KOOPINV_DB=os.path.join(work, "never.sqlite"))
    done = subprocess.run([koopinv, "run", path, "--check", "--no-store"], cwd=work, env=env,
                          capture_output=True, text=True, timeout=60)
    return done.returncode, done.stderr


def schema_errors(validator, document):
    return sorted(validator.iter_errors(document), key=lambda e: list(e.absolute_path))


def describe(errors):
    e = errors[0]
    return "/".join(str(p) for p in e.absolute_path) + ": " + e.message[:300]


with open(os.path.join(source, "assets", "study.schema.json"), encoding="utf-8") as f:
    schema = json.load(f)
jsonschema.Draft7Validator.check_schema(schema)
validator = jsonschema.Draft7Validator(schema)

# ---- 1b. every field docs/study-files.md lists is a property of the schema


def subschemas(node):
    """`node` and the schemas it is made of ($ref, allOf, anyOf, oneOf), resolved."""
    if "$ref" in node:
        target = schema
        for part in node["$ref"].lstrip("#/").split("/"):
            target = target[part]
        return subschemas(target)
    found = [node]
    for keyword in ("allOf", "anyOf", "oneOf"):
        for member in node.get(keyword, []):
            found += subschemas(member)
    return found


def has_field(node, parts):
    if not parts:
        return True
    head, rest = parts[0], parts[1:]
    for candidate in subschemas(node):
        if head == "[i]" and isinstance(candidate.get("items"), dict) and has_field(candidate["items"], rest):
            return True
        if head in candidate.get("properties", {}) and has_field(candidate["properties"][head], rest):
            return True
    return False


def documented_fields(markdown):
    """The field paths in the first column of the tables of ## Fields and ## The report member."""
    sections = re.split(r"^## ", markdown, flags=re.M)
    kinds = {"sine": "reference", "multisine": "reference", "schroeder-multisine": "reference",
             "smooth-step": "reference", "disturbance": "identification.disturbance"}
    fields = []
    for section in sections:
        if not (section.startswith("Fields") or section.startswith("The report member")):
            continue
        for row in re.findall(r"^\| ([^|]*) \|", section, re.M):
            prefix = re.match(r"([a-z-]+): ", row)
            previous = None
            for token in re.findall(r"`([^`]+)`", row):
                if token.startswith("."):  # `report.captions.tracking`, `.error`
                    token = previous.rsplit(".", 1)[0] + token
                elif prefix:
                    token = kinds[prefix.group(1)] + "." + token
                previous = token
                fields.append(token)
    return fields


with open(os.path.join(source, "docs", "study-files.md"), encoding="utf-8") as f:
    fields = documented_fields(f.read())
for field in fields:
    if not has_field(schema, field.replace("[i]", ".[i]").split(".")):
        fail("docs/study-files.md lists the field %s, which the schema does not have" % field)
print("%d documented fields found in the schema" % len(fields))
if len(fields) < 50:
    fail("expected the 50 or more fields of docs/study-files.md's tables, read %d" % len(fields))

# ---- 2. what koopinv ships and documents is accepted


def whole_studies_in(markdown):
    """The ```json blocks of `markdown` that are whole studies, and how many were fragments."""
    studies, fragments = [], 0
    for i, block in enumerate(re.findall(r"^```json[ \t]*\n(.*?)^```", markdown, re.S | re.M)):
        looks_whole = re.search(r'^\s*"(plant|cases)"\s*:', block, re.M) is not None
        try:
            document = json.loads(block)
        except ValueError as error:
            if looks_whole:
                fail("a ```json block with a \"plant\" or \"cases\" key is not JSON: %s" % error)
            fragments += 1
            continue
        if isinstance(document, dict) and ("plant" in document or "cases" in document):
            studies.append((i, document))
        else:
            fragments += 1
    return studies, fragments


documents = []  # (where, document)
for path in sorted(glob.glob(os.path.join(source, "assets", "studies", "*.json"))):
    with open(path, encoding="utf-8") as f:
        documents.append((os.path.relpath(path, source), json.load(f)))
builtins = len(documents)
for path in sorted(glob.glob(os.path.join(source, "examples", "**", "*.json"), recursive=True)):
    with open(path, encoding="utf-8") as f:
        document = json.load(f)
    if isinstance(document, dict) and ("plant" in document or "cases" in document):
        documents.append((os.path.relpath(path, source), document))
examples = len(documents) - builtins
fragments = 0
for path in [os.path.join(source, "README.md")] + sorted(glob.glob(os.path.join(source, "docs", "*.md"))):
    with open(path, encoding="utf-8") as f:
        studies, skipped = whole_studies_in(f.read())
    fragments += skipped
    documents += [("%s (```json block %d)" % (os.path.relpath(path, source), i), d) for i, d in studies]
documented = len(documents) - builtins - examples
print("%d built-in studies, %d under examples/, %d whole studies in the docs (%d fragments skipped)"
      % (builtins, examples, documented, fragments))
if builtins < 8:
    fail("expected the 8 built-in studies or more, found %d" % builtins)
if documented < 1:
    fail("expected at least one whole study in the docs (docs/study-files.md shows paper-disturbed), found none")

with tempfile.TemporaryDirectory() as work:
    for where, document in documents:
        errors = schema_errors(validator, document)
        if errors:
            fail("%s: refused by the schema: %s" % (where, describe(errors)))
        code, err = koopinv_check(document, work)
        if code != 0:
            fail("%s: koopinv run --check exits %d: %s" % (where, code, err.strip()[:300]))

    # ---- 3. wrong documents are refused, differently right ones accepted
    with open(os.path.join(source, "assets", "studies", "paper-disturbed.json"), encoding="utf-8") as f:
        base = json.load(f)

    def edited(edit):
        document = copy.deepcopy(base)
        edit(document)
        return document

    def rename(section, old, new):
        def edit(d):
            d[section][new] = d[section].pop(old)
        return edit

    def put(path, value):
        def edit(d):
            node = d
            for key in path[:-1]:
                node = node[key]
            node[path[-1]] = value
        return edit

    def remove(key):
        return lambda d: d.pop(key)

    wrong = [
        ("a misspelled key (identification.sample)", rename("identification", "samples", "sample")),
        ("a misspelled top-level key (nme)", lambda d: d.update(nme=d.pop("name"))),
        ("a misspelled key in a case (cases[0].tracking.horizn)", put(["cases"], [{"label": "a", "tracking": {"horizn": 50}}])),
        ("a key a case may not set (cases[0].seed)", put(["cases"], [{"label": "a", "seed": 2}])),
        ("a wrong type (operator.N a string)", put(["operator", "N"], "20")),
        ("a wrong type (tracking an array)", put(["tracking"], [100])),
        ("a fractional integer (identification.samples.count 1.5)", put(["identification", "samples", "count"], 1.5)),
        ("a bad hold (simulation.identify_with fo)", put(["simulation", "identify_with"], "fo")),
        ("a bad reference kind (cosine)", put(["reference", "kind"], "cosine")),
        ("a key of another reference kind (a sine with components)", put(["reference", "components"], [])),
        ("a bad method (inverse)", put(["method"], "inverse")),
        ("a bad claim kind (bound)", put(["report", "claim", "kind"], "bound")),
        ("a number out of range (rank_threshold 1)", put(["identification", "rank_threshold"], 1)),
        ("a negative disturbance (tracking.disturbance.w -0.1)", put(["tracking", "disturbance", "w"], -0.1)),
        ("a zero step (simulation.step 0)", put(["simulation", "step"], 0)),
        ("a missing required field (operator)", remove("operator")),
        ("a missing required field (identification.samples.count)", lambda d: d["identification"]["samples"].pop("count")),
        ("both plant forms", put(["plant", "numerator"], [1])),
        ("both seed and seeds", put(["seeds"], [1, 2])),
        ("a zero leading coefficient", lambda d: d.update(plant={"numerator": [0, 1], "denominator": [1, 3, 2]})),
        ("a shifted design without settle", put(["identification", "design"], "shifted")),
        ("a ridge without lambda", put(["identification", "regularisation"], {"kind": "ridge"})),
        ("holdout_every without lambda holdout", put(["identification", "regularisation"], {"kind": "ridge", "lambda": "gcv", "holdout_every": 3})),
        ("a bound with falls-with-repetitions", put(["report", "claim"], {"kind": "falls-with-repetitions", "bound": 1, "text": "x"})),
        ("a sweep key that is not a case field (operatr.N)", put(["sweep"], {"operatr.N": [10, 20]})),
        ("store_series of the wrong type", put(["store_series"], 5)),
        ("a $schema that is not a string", put(["$schema"], 3)),
    ]
    right = [
        ("a $schema key", put(["$schema"], "../assets/study.schema.json")),
        ("a case overriding one key of the reference", put(["cases"], [{"label": "a", "reference": {"frequency": 0.2}}])),
        ("a case overriding one sample field", put(["cases"], [{"label": "a", "identification": {"samples": {"count": 50}}}])),
        ("a plant as a transfer function with G input", lambda d: d.update(plant={"numerator": [1, 1, -2], "denominator": [1, 3.5, 5.5, 4, 1], "G": "input"})),
        ("ridge with gcv", put(["identification", "regularisation"], {"kind": "ridge", "lambda": "gcv"})),
        ("a sweep", put(["sweep"], {"operator.N": [10, 20]})),
        ("integers written with a fraction part of zero", put(["operator", "N"], 20.0)),
    ]
    for what, edit in wrong:
        document = edited(edit)
        if not schema_errors(validator, document):
            fail("the schema accepts %s" % what)
        code, err = koopinv_check(document, work)
        if code != 2:
            fail("koopinv exits %d, not 2, on %s (so it is no wrong document): %s" % (code, what, err.strip()[:200]))
    for what, edit in right:
        document = edited(edit)
        errors = schema_errors(validator, document)
        if errors:
            fail("the schema refuses %s: %s" % (what, describe(errors)))
        code, err = koopinv_check(document, work)
        if code != 0:
            fail("koopinv exits %d on %s: %s" % (code, what, err.strip()[:200]))
    print("%d wrong documents and %d right ones tried" % (len(wrong), len(right)))

if failures:
    print("%d failure(s)" % len(failures))
    sys.exit(1)
print("passed")

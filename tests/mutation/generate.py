"""Deterministic mutants of the shipped example inputs (examples/), for the mutation suite.

Every example JSON file is parsed, and each mutation operator is applied at every place it fits: a key
dropped, a value replaced by one of another type, a number replaced by an extreme or out-of-range value,
a string replaced by an empty, huge or odd one, an unknown key added, a key repeated (in the raw text),
10^5-deep nesting spliced in, a sweep made huge, the file truncated or damaged at seeded offsets. The
full list is sorted and then sampled with a fixed seed, so every run tries the same mutants.

Each mutant records what it is expected to do:
- "invalid": the input must be refused (exit 2) with a message naming the file (and, for a mutant
  aimed at one JSON value, a JSON path at, above or below that value);
- "any": the mutant may still be valid (a changed number still in range); the command decides, and the
  test only asserts that it ends cleanly (exit 0 or 2) and, on 2, names the file and a JSON path.

Run it directly to list the mutants: python3 tests/mutation/generate.py [--all]
"""

import copy
import json
import os
import random
import sys

SEED = 20240611
SOURCE = os.environ.get("TOUGHNESS_SOURCE_DIR", os.path.join(os.path.dirname(__file__), "..", ".."))
EXAMPLES = os.path.join(SOURCE, "examples")

# Mutants kept per example file (sampled from all of its mutants with SEED); the whole suite stays within
# its time budget on two cores.
PER_FILE = 45
DEEP = 100000


class Raw:
    """A JSON token written as is (NaN, Infinity, 1e400, a deeply nested array)."""

    def __init__(self, text):
        self.text = text

    def __repr__(self):
        return f"Raw({self.text[:20]!r})"


def dumps(v, dup=None, ptr=""):
    """JSON text of `v`; Raw values verbatim; the object at pointer `dup` repeats its first key."""
    if isinstance(v, Raw):
        return v.text
    if isinstance(v, dict):
        items = [f"{json.dumps(k)}: {dumps(x, dup, ptr + '/' + esc(k))}" for k, x in v.items()]
        if ptr == dup and v:
            k, x = next(iter(v.items()))
            items.append(f"{json.dumps(k)}: {dumps(x)}")
        return "{" + ", ".join(items) + "}"
    if isinstance(v, list):
        return "[" + ", ".join(dumps(x, dup, f"{ptr}/{i}") for i, x in enumerate(v)) + "]"
    return json.dumps(v)


def esc(k):
    return k.replace("~", "~0").replace("/", "~1")


def walk(v, ptr=""):
    """(pointer, value) of every node below the root, depth first, in document order."""
    if isinstance(v, dict):
        for k, x in v.items():
            p = ptr + "/" + esc(k)
            yield p, x
            yield from walk(x, p)
    elif isinstance(v, list):
        for i, x in enumerate(v):
            p = f"{ptr}/{i}"
            yield p, x
            yield from walk(x, p)


def split(ptr):
    return [t.replace("~1", "/").replace("~0", "~") for t in ptr.split("/")[1:]]


def with_value(doc, ptr, new=None, drop=False):
    d = copy.deepcopy(doc)
    parts = split(ptr)
    node = d
    for t in parts[:-1]:
        node = node[int(t)] if isinstance(node, list) else node[t]
    last = parts[-1]
    key = int(last) if isinstance(node, list) else last
    if drop:
        del node[key]
    else:
        node[key] = new
    return d


def kind_of(rel, doc):
    """The input kind of an example: which command reads it."""
    if isinstance(doc, dict) and "base" in doc and "parameters" in doc:
        return "calibration"
    if rel.startswith("pd/"):
        return "pd"
    if rel.startswith("materials/"):
        return "material"
    return "manifest"


def is_number(v):
    return isinstance(v, (int, float)) and not isinstance(v, bool)


# Replacements of another JSON type for a value of each type.
TYPE_SWAPS = {
    "number": ["1", [], {}, None, True],
    "string": [1, [], {}, None, False],
    "object": [[], "x", 1, None],
    "array": [{}, "x", 1, None],
    "bool": ["true", 1, None],
    "null": ["x", 1, {}],
}
# Numbers that are never JSON (must fail to parse) and numbers that may or may not be in range.
BAD_NUMBER_TOKENS = ["NaN", "Infinity", "-Infinity", "1e400", "-1e400"]
ODD_NUMBERS = [1e308, -1e308, -1, 0, -0.0, 5e-324, 1e9, 0.5, 18446744073709551616, -9223372036854775809,
               9007199254740993]
ODD_STRINGS = ["", " ", "x" * 100000, "\u0000", "\u00e9\u2202\U0001F600", "../../etc/passwd", "null", "1e3"]


def type_name(v):
    if v is None:
        return "null"
    if isinstance(v, bool):
        return "bool"
    if is_number(v):
        return "number"
    if isinstance(v, str):
        return "string"
    if isinstance(v, dict):
        return "object"
    return "array"


def mutants_of(rel, text):
    """Every mutant of one example file: dicts with id, example, kind, op, pointer, expect, data (bytes)."""
    doc = json.loads(text)
    kind = kind_of(rel, doc)
    out = []

    def add(op, ptr, variant, data, expect):
        """data: the mutant's text or bytes, or a function making them (called for sampled mutants only)."""
        out.append({"id": f"{rel}:{op}:{ptr or '(document)'}:{variant}", "example": rel, "kind": kind,
                    "op": op, "pointer": ptr, "expect": expect, "data": data})

    def sub(ptr, new=None, drop=False, dup=None):
        return lambda: dumps(with_value(doc, ptr, new, drop) if ptr else new, dup=dup)

    nodes = list(walk(doc))
    parents = {p: v for p, v in nodes}
    parents[""] = doc
    for ptr, v in nodes:
        parent = parents[ptr.rsplit("/", 1)[0]]
        if isinstance(parent, dict):
            add("drop", ptr, "", sub(ptr, drop=True), "any")
        t = type_name(v)
        for i, new in enumerate(TYPE_SWAPS[t]):
            add("type", ptr, f"{t}->{type_name(new)}{i}", sub(ptr, new), "any")
        if is_number(v):
            for tok in BAD_NUMBER_TOKENS:
                add("number-token", ptr, tok, sub(ptr, Raw(tok)), "invalid")
            for x in ODD_NUMBERS:
                add("number", ptr, repr(x), sub(ptr, x), "any")
        if isinstance(v, str):
            for i, s in enumerate(ODD_STRINGS):
                add("string", ptr, f"s{i}", sub(ptr, s), "any")
            # a byte that is not UTF-8 inside the string
            add("string-bytes", ptr, "xff",
                lambda ptr=ptr: sub(ptr, Raw('"a\udcff"'))().encode("utf-8", "surrogateescape"), "invalid")
        if isinstance(v, (dict, list)):
            add("deep", ptr, "array", sub(ptr, Raw("[" * DEEP + "]" * DEEP)), "invalid")
        if isinstance(v, dict):
            add("unknown-key", ptr, "", sub(ptr, {**v, "zz_unknown_key": 1}), "invalid")
            if v:
                add("duplicate-key", ptr, "", sub("", doc, dup=ptr), "invalid")
        if isinstance(v, dict) and ptr.endswith("/range"):
            for n in [1e9, 18446744073709551616, 100001, -1, 0, 2.5, "5"]:
                huge = {**v, "num": n}
                add("huge-sweep", ptr, f"num={n}", sub(ptr, huge), "invalid")
        if isinstance(v, dict) and "sweep" in v and isinstance(v["sweep"], list) and v["sweep"]:
            add("huge-sweep", ptr + "/sweep", "200001", sub(ptr + "/sweep", [v["sweep"][0]] * 200001),
                "invalid")
            add("huge-sweep", ptr + "/sweep", "empty", sub(ptr + "/sweep", []), "invalid")
    # the whole document
    if isinstance(doc, dict):
        add("unknown-key", "", "", sub("", {**doc, "zz_unknown_key": 1}), "invalid")
        add("duplicate-key", "", "", sub("", doc, dup=""), "invalid")
        for k in doc:
            add("only-key", "/" + esc(k), "", sub("", {k: doc[k]}), "any")
    for i, new in enumerate([[], {}, "x", 1, None, [doc]]):
        add("document", "", f"{type_name(new)}{i}", sub("", new), "invalid")
    add("deep", "", "array", "[" * DEEP + "]" * DEEP, "invalid")
    add("deep", "", "object", '{"a":' * DEEP + "1" + "}" * DEEP, "invalid")
    add("bytes", "", "empty", b"", "invalid")
    add("bytes", "", "bom", b"\xef\xbb\xbf" + text.encode(), "any")
    add("bytes", "", "nul", text.encode() + b"\x00", "invalid")
    add("bytes", "", "trailing", text + "\n}", "invalid")
    add("bytes", "", "two-documents", text + "\n" + text, "invalid")
    # truncations at seeded offsets (and the first and last bytes), never leaving a complete document
    body = text.rstrip()
    rng = random.Random(f"{SEED}:{rel}")
    cuts = sorted({1, len(body) - 1, *rng.sample(range(2, len(body) - 1), 12)})
    for c in cuts:
        add("truncate", "", str(c), text[:c], "invalid")
    # seeded single-byte damage: a byte replaced by one that cannot appear in that place of a JSON file
    data = text.encode()
    for off in sorted(rng.sample(range(len(data)), 8)):
        d = bytearray(data)
        d[off] = 0x01
        add("flip", "", str(off), bytes(d), "invalid")
    return out


def csv_mutants(rel, text):
    """Mutants of a calibration's CSV data file; the calibration file that reads it is validated."""
    lines = text.splitlines(keepends=True)
    data = [i for i, ln in enumerate(lines) if ln.strip() and not ln.startswith("#")]
    header, rows = data[0], data[1:]
    out = []

    def add(variant, body, expect="invalid"):
        out.append({"id": f"{rel}:csv:{variant}", "example": rel, "kind": "csv", "op": "csv", "pointer": "",
                    "expect": expect, "data": body.encode("utf-8") if isinstance(body, str) else body})

    def cell(row, col, value):
        ls = list(lines)
        cells = ls[row].rstrip("\n").split(",")
        cells[col] = value
        ls[row] = ",".join(cells) + "\n"
        return "".join(ls)

    ncol = len(lines[header].split(","))
    for r in rows[:2]:
        for c in range(ncol):
            for v in ["", "nan", "inf", "-1", "1e400", "x", "0"]:
                add(f"cell{r}.{c}={v}", cell(r, c, v), "any")
        add(f"short-row{r}", "".join(lines[:r] + [lines[r].rsplit(",", 1)[0] + "\n"] + lines[r + 1:]))
        add(f"long-row{r}", "".join(lines[:r] + [lines[r].rstrip("\n") + ",1\n"] + lines[r + 1:]))
    add("no-header", "".join(ln for i, ln in enumerate(lines) if i != header))
    add("no-rows", "".join(ln for i, ln in enumerate(lines) if i not in rows))
    add("empty", "")
    add("binary", bytes(range(256)))
    rng = random.Random(f"{SEED}:{rel}")
    for c in sorted(rng.sample(range(1, len(text) - 1), 6)):
        add(f"truncate{c}", text[:c], "any")
    return out


def example_files():
    files = []
    for sub in ("campaigns", "cases", "materials", "pd", "calibration"):
        d = os.path.join(EXAMPLES, sub)
        for f in sorted(os.listdir(d)):
            if f.endswith(".json") or f.endswith(".csv"):
                files.append(f"{sub}/{f}")
    return files


def all_mutants(per_file=PER_FILE):
    """The sampled mutants of every example, in a fixed order; per_file=None keeps all of them."""
    out = []
    for rel in example_files():
        with open(os.path.join(EXAMPLES, rel), encoding="utf-8") as f:
            text = f.read()
        ms = csv_mutants(rel, text) if rel.endswith(".csv") else mutants_of(rel, text)
        if per_file is not None and len(ms) > per_file:
            rng = random.Random(f"{SEED}:sample:{rel}")
            keep = set(rng.sample(range(len(ms)), per_file))
            ms = [m for i, m in enumerate(ms) if i in keep]
        for m in ms:
            if callable(m["data"]):
                m["data"] = m["data"]()
            if isinstance(m["data"], str):
                m["data"] = m["data"].encode("utf-8")
        out.extend(ms)
    return out


if __name__ == "__main__":
    ms = all_mutants(None if "--all" in sys.argv else PER_FILE)
    for m in ms:
        print(m["expect"], m["id"][:160])
    print(len(ms), "mutants", file=sys.stderr)

#!/usr/bin/env python3
"""Checks that the equation index of docs/model.md and the code agree (ctest
Docs.ModelIndexMatchesCode; Docs.ModelIndexCheckCanFail runs --self-test).

A citation is "E<n>" in a source file (a range "E<a>-E<b>" cites every number in it),
with or without a file in front ("docs/model.md E5", or the older "MODEL.md E5"). The
check fails when
  - code cites an equation that has no row in the index, or E1..E28 lacks a row;
  - a row names a file that does not exist, or a function that is not defined in it
    (for "Class::name": "name(" in the file and "Class" in it or its .hpp/.cpp sibling);
  - a row's file (or its .hpp/.cpp sibling) does not cite the row's equation;
  - a "docs/model.md section N" / "MODEL.md N.M" / "... table N" reference in the
    repository names a section or table that docs/model.md does not have.
Usage: check_model_index.py [--root DIR] [--self-test]
"""
import pathlib
import re
import sys

N_EQUATIONS = 28
SCAN_DIRS = ["lib", "tools", "tests", "workflow", "docs", "config"]
SCAN_FILES = ["CMakeLists.txt", "README.md", "CONTRIBUTING.md"]
SKIP_DIRS = {"data", "__pycache__", ".snakemake", "figures"}
SUFFIXES = {".cpp", ".hpp", ".h", ".in", ".py", ".smk", ".txt", ".json", ".yaml", ".yml",
            ".sh", ".cmake", ".md"}
MODEL = "docs/model.md"
SELF = "tests/docs/check_model_index.py"  # its self-test strings are not citations

CITE = re.compile(r"(?<![A-Za-z0-9_])E(\d{1,2})(?:\s*-\s*E(\d{1,2}))?(?![A-Za-z0-9_])")
ROW = re.compile(r"^\|\s*E(\d+)\s*\|[^|]*\|\s*`([^`]+)`\s*\|([^|]*)\|\s*$")
SECTION_REF = re.compile(r"(?:docs/model|MODEL)\.md,?\s+(?:sections?\s+)?(\d+(?:\.\d+)?)\b")
TABLE_REF = re.compile(r"(?:docs/model|MODEL)\.md,?\s+table\s+(\d+)")


def cited_numbers(text):
    out = set()
    for m in CITE.finditer(text):
        a = int(m.group(1))
        b = int(m.group(2)) if m.group(2) else a
        if b < a or b - a > N_EQUATIONS:
            b = a
        out.update(range(a, b + 1))
    return out


def source_files(root):
    files = {}
    for d in SCAN_DIRS:
        base = root / d
        if not base.is_dir():
            continue
        for p in base.rglob("*"):
            rel = p.relative_to(root)
            if any(part in SKIP_DIRS for part in rel.parts) or not p.is_file():
                continue
            if (p.suffix in SUFFIXES or p.name == "Snakefile") and rel.as_posix() != SELF:
                files[rel.as_posix()] = p.read_text(errors="replace")
    for f in SCAN_FILES:
        p = root / f
        if p.is_file():
            files[f] = p.read_text(errors="replace")
    return files


def parse_index(model_text):
    """Rows (equation, file, [functions]) of the index table of docs/model.md."""
    rows = []
    in_index = False
    for line in model_text.splitlines():
        if line.startswith("## "):
            in_index = line.strip().lower().startswith("## index")
            continue
        if not in_index:
            continue
        m = ROW.match(line)
        if m:
            funcs = re.findall(r"`([^`]+)`", m.group(3))
            rows.append((int(m.group(1)), m.group(2).strip(), funcs))
    return rows


def sections_of(model_text):
    secs, tables = set(), set()
    for line in model_text.splitlines():
        m = re.match(r"^#{2,4}\s+(\d+(?:\.\d+)?)\.?\s", line)
        if m:
            secs.add(m.group(1))
        m = re.match(r"^#{2,4}\s+Table\s+(\d+)", line)
        if m:
            tables.add(m.group(1))
    return secs, tables


def sibling(path):
    p = pathlib.PurePosixPath(path)
    other = {".cpp": ".hpp", ".hpp": ".cpp"}.get(p.suffix)
    return str(p.with_suffix(other)) if other else None


def defines(text, func):
    name = func.split("::")[-1]
    return re.search(r"(?<![A-Za-z0-9_])" + re.escape(name) + r"\s*\(", text) is not None


def check(model_text, files):
    """Returns a list of problems (empty: index and code agree)."""
    problems = []
    rows = parse_index(model_text)
    indexed = {eq for eq, _, _ in rows}
    if not rows:
        problems.append(f"{MODEL}: no index rows found (section '## Index')")
    for eq in range(1, N_EQUATIONS + 1):
        if eq not in indexed:
            problems.append(f"{MODEL}: index has no row for E{eq}")
    # Code -> index.
    for path, text in sorted(files.items()):
        if path == MODEL:
            continue
        for eq in sorted(cited_numbers(text)):
            if eq not in indexed:
                problems.append(f"{path}: cites E{eq}, which the index of {MODEL} lacks")
    # Index -> code.
    for eq, path, funcs in rows:
        text = files.get(path)
        if text is None:
            problems.append(f"{MODEL}: E{eq} names {path}, which does not exist")
            continue
        sib = sibling(path)
        both = text + "\n" + files.get(sib, "") if sib else text
        if not funcs:
            problems.append(f"{MODEL}: E{eq} ({path}) names no function")
        for f in funcs:
            if not defines(text, f):
                problems.append(f"{MODEL}: E{eq} names {f}, which {path} does not define")
            elif "::" in f and f.split("::")[0] not in both:
                problems.append(f"{MODEL}: E{eq} names {f}, but {path} has no {f.split('::')[0]}")
        if eq not in cited_numbers(both):
            problems.append(f"{MODEL}: E{eq} names {path}, which does not cite E{eq}")
    # Section and table references anywhere in the repository.
    secs, tables = sections_of(model_text)
    for path, text in sorted(files.items()):
        for m in SECTION_REF.finditer(text):
            if m.group(1) not in secs:
                problems.append(f"{path}: refers to section {m.group(1)} of {MODEL}, which has no such section")
        for m in TABLE_REF.finditer(text):
            if m.group(1) not in tables:
                problems.append(f"{path}: refers to table {m.group(1)} of {MODEL}, which has no such table")
    return problems


def self_test(model_text, files):
    """Each mutation of a consistent (index, code) pair must be reported."""
    base = check(model_text, files)
    if base:
        return ["the unmodified tree must pass, but: " + "; ".join(base)]
    rows = parse_index(model_text)
    eq0, file0, funcs0 = rows[0]
    lines = model_text.splitlines(keepends=True)

    def without_rows_of(eq):
        return "".join(l for l in lines if not (ROW.match(l.rstrip("\n")) and ROW.match(l.rstrip("\n")).group(1) == str(eq)))

    row0 = next(l for l in lines if ROW.match(l.rstrip("\n")))
    cases = {
        "an equation without a row": (without_rows_of(2), files),
        "a function that does not exist": (model_text.replace(row0, row0.replace(f"`{funcs0[0]}`", "`no_such_function_xyz`")), files),
        "a file that does not exist": (model_text.replace(row0, row0.replace(f"`{file0}`", "`lib/no/such_file.cpp`")), files),
        "a row whose file does not cite it": (model_text.replace(row0, row0.replace(f"| E{eq0} |", "| E19 |", 1)), files),
        "code citing an equation beyond the index": (model_text, {**files, "lib/x/new.cpp": "// E29: new\n"}),
        "a range reaching beyond the index": (model_text, {**files, "lib/x/new.cpp": "// E27-E30\n"}),
        "a section that does not exist": (model_text, {**files, "lib/x/new.cpp": "// docs/model.md section 9\n"}),
        "an old-style section that does not exist": (model_text, {**files, "lib/x/new.cpp": "// MODEL.md 4.7\n"}),
    }
    failed = []
    for name, (m, f) in cases.items():
        if not check(m, f):
            failed.append(name)
    # Both citation forms are accepted.
    for form in ("// MODEL.md E5 and section 4.3\n", "// docs/model.md E5 and docs/model.md section 4.3\n"):
        extra = check(model_text, {**files, "lib/x/new.cpp": form})
        if extra:
            failed.append("accepting " + form.strip() + ": " + "; ".join(extra))
    return failed


def main():
    args = sys.argv[1:]
    root = pathlib.Path(__file__).resolve().parent.parent.parent
    if "--root" in args:
        root = pathlib.Path(args[args.index("--root") + 1]).resolve()
    model_path = root / MODEL
    if not model_path.is_file():
        print(f"{model_path}: missing", file=sys.stderr)
        return 1
    model_text = model_path.read_text()
    files = source_files(root)
    if "--self-test" in args:
        failed = self_test(model_text, files)
        for f in failed:
            print(f"self-test: not detected: {f}", file=sys.stderr)
        print("self-test: every mutation was detected" if not failed else "self-test FAILED")
        return 1 if failed else 0
    problems = check(model_text, files)
    for p in problems:
        print(p, file=sys.stderr)
    if problems:
        print(f"{len(problems)} problem(s): update the index of {MODEL} or the citation", file=sys.stderr)
        return 1
    rows = parse_index(model_text)
    print(f"{MODEL}: {len(rows)} index rows, E1-E{N_EQUATIONS}, agree with the code")
    return 0


if __name__ == "__main__":
    sys.exit(main())

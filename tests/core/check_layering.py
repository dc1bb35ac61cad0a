#!/usr/bin/env python3
"""Checks the module layering of lib/ against docs/architecture.md (ctest
Layering.IncludesFollowTheDeclaredDependencies).

The dependency table of docs/architecture.md ("| `module` | depends on |") is the
declaration. The check fails when
  - a file of lib/<m>/ includes "<other>/..." for a module other than m, core and the
    modules of m's row;
  - lib/<m>/CMakeLists.txt's shearagg_add_module(... DEPS ...) names other modules of
    the project than the row (both ways: a missing one and an extra one);
  - a module of lib/ has no row, or a row names no module of lib/.
Before the real check it runs itself on made-up inputs with one fault of each kind
and fails if any goes unnoticed.
Usage: check_layering.py [--root DIR]
"""
import pathlib
import re
import sys

ROW = re.compile(r"^\|\s*`(\w+)`\s*\|\s*([^|]*)\|\s*$")
INCLUDE = re.compile(r'^\s*#\s*include\s+"(\w+)/', re.M)
MODULE_CALL = re.compile(r"shearagg_add_module\((.*?)\)", re.S)
SOURCES = {".cpp", ".hpp", ".h", ".in"}


def table(text):
    """{module: set of dependencies} from the dependency table."""
    rows, inside = {}, False
    for line in text.splitlines():
        if re.match(r"^\|\s*module\s*\|\s*depends on\s*\|", line):
            inside = True
            continue
        if inside:
            if not line.startswith("|"):
                break
            m = ROW.match(line)
            if m:
                deps = {d.strip() for d in m.group(2).split(",") if d.strip() not in ("", "-")}
                rows[m.group(1)] = deps
    return rows


def declared_deps(cmake_text, modules):
    m = MODULE_CALL.search(cmake_text)
    if not m:
        return None
    words = m.group(1).split()
    deps = set()
    if "DEPS" in words:
        for w in words[words.index("DEPS") + 1:]:
            if w.startswith("shearagg_") and w[len("shearagg_"):] in modules:
                deps.add(w[len("shearagg_"):])
    return deps


def check(rows, sources, cmakes):
    """rows: {m: deps}; sources: {m: {file: text}}; cmakes: {m: text}. Returns problems."""
    problems = []
    modules = set(sources)
    for m in sorted(modules - set(rows)):
        problems.append(f"docs/architecture.md: module '{m}' has no row in the dependency table")
    for m in sorted(set(rows) - modules):
        problems.append(f"docs/architecture.md: row '{m}' names no module of lib/")
    for m in sorted(modules & set(rows)):
        allowed = {m, "core"} | rows[m]
        for f, text in sorted(sources[m].items()):
            for inc in INCLUDE.findall(text):
                if inc in modules and inc not in allowed:
                    problems.append(f"{f}: includes {inc}/, which module '{m}' does not depend on "
                                    f"(docs/architecture.md: {', '.join(sorted(rows[m])) or '-'})")
        deps = declared_deps(cmakes.get(m, ""), modules)
        if deps is None:
            problems.append(f"lib/{m}/CMakeLists.txt: no shearagg_add_module(...)")
        elif deps != rows[m]:
            problems.append(f"lib/{m}/CMakeLists.txt: DEPS name {sorted(deps)}, docs/architecture.md {sorted(rows[m])}")
    return problems


def self_test():
    rows = {"core": set(), "a": {"core"}, "b": {"a"}}
    good_src = {"core": {"lib/core/x.hpp": '#include <vector>\n'},
                "a": {"lib/a/a.cpp": '#include "core/x.hpp"\n#include "a/a.hpp"\n'},
                "b": {"lib/b/b.cpp": '#include "a/a.hpp"\n#include "core/x.hpp"\n'}}
    good_cm = {"core": "shearagg_add_module(core SOURCES x.cpp)",
               "a": "shearagg_add_module(a SOURCES a.cpp DEPS shearagg_core)",
               "b": "shearagg_add_module(b\n  SOURCES b.cpp\n  DEPS shearagg_a Eigen3::Eigen)"}
    failures = []
    if check(rows, good_src, good_cm):
        failures.append(f"a correct layering was refused: {check(rows, good_src, good_cm)}")
    bad_include = {**good_src, "a": {"lib/a/a.cpp": '#include "b/b.hpp"\n'}}
    bad_cmake_extra = {**good_cm, "b": "shearagg_add_module(b SOURCES b.cpp DEPS shearagg_a shearagg_core)"}
    bad_cmake_missing = {**good_cm, "a": "shearagg_add_module(a SOURCES a.cpp)"}
    no_row = {k: v for k, v in rows.items() if k != "b"}
    extra_row = {**rows, "ghost": set()}
    for name, args in [("an include of a module not depended on", (rows, bad_include, good_cm)),
                       ("an extra DEPS module", (rows, good_src, bad_cmake_extra)),
                       ("a missing DEPS module", (rows, good_src, bad_cmake_missing)),
                       ("a module without a row", (no_row, good_src, good_cm)),
                       ("a row without a module", (extra_row, good_src, good_cm))]:
        if not check(*args):
            failures.append(f"{name} went unnoticed")
    return failures


def main(argv):
    root = pathlib.Path(argv[argv.index("--root") + 1]) if "--root" in argv else pathlib.Path(__file__).resolve().parents[2]
    failures = self_test()
    if failures:
        for f in failures:
            print(f"check_layering self-test: {f}", file=sys.stderr)
        return 1
    lib = root / "lib"
    sources, cmakes = {}, {}
    for d in sorted(p for p in lib.iterdir() if p.is_dir()):
        sources[d.name] = {p.relative_to(root).as_posix(): p.read_text()
                           for p in d.rglob("*") if p.is_file() and p.suffix in SOURCES}
        cm = d / "CMakeLists.txt"
        cmakes[d.name] = cm.read_text() if cm.is_file() else ""
    rows = table((root / "docs" / "architecture.md").read_text())
    if not rows:
        print("docs/architecture.md: no dependency table ('| module | depends on |')", file=sys.stderr)
        return 1
    problems = check(rows, sources, cmakes)
    for p in problems:
        print(p, file=sys.stderr)
    if not problems:
        print(f"layering: {len(sources)} modules, includes and DEPS as docs/architecture.md declares")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))

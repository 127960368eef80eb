#!/usr/bin/env python3
"""docs/architecture.md's target graph matches the build's, and the layering rules hold.

The build writes BUILD/conav_targets.txt ("target: item item ...", every target under src/ with what it links).
docs/architecture.md holds the graph in a fenced block whose info string is `targets`, a line per target:
`NAME -> DEP DEP ...` (conav targets only; `#` starts a comment). This checks that

- every target of this build is in the doc, and links exactly the conav targets the doc says (of those this
  build has: a dependency behind an option that is off is not counted);
- the doc names no target the build lacks, unless its comment says which option builds it ("CONAV_WITH_...");
- a library that only reads or draws results (conav_io, conav_plot, conav_suite_files) has neither
  conav_sim nor MuJoCo anywhere on its link line (the transitive closure of what it links).

Usage: check_architecture.py --doc docs/architecture.md --targets BUILD/conav_targets.txt
"""
import argparse
import re
import sys

READERS = ("conav_io", "conav_plot", "conav_suite_files")
FORBIDDEN = ("conav_sim", "mujoco::mujoco")


def build_graph(path):
    graph = {}
    for line in open(path, encoding="utf-8"):
        line = line.strip()
        if not line:
            continue
        name, _, items = line.partition(":")
        graph[name.strip()] = items.split()
    return graph


def doc_graph(path):
    text = open(path, encoding="utf-8").read()
    blocks = re.findall(r"^```targets\n(.*?)^```", text, re.S | re.M)
    if len(blocks) != 1:
        sys.exit(f"{path}: expected one ```targets block, found {len(blocks)}")
    graph, optional = {}, set()
    for line in blocks[0].splitlines():
        body, _, comment = line.partition("#")
        if not body.strip():
            continue
        name, arrow, deps = body.partition("->")
        if not arrow:
            sys.exit(f"{path}: a targets line needs 'NAME -> DEPS': {line!r}")
        graph[name.strip()] = set(deps.split())
        if "CONAV_WITH_" in comment or "CONAV_BUILD_" in comment:
            optional.add(name.strip())
    return graph, optional


def closure(graph, name):
    seen, todo = set(), [name]
    while todo:
        for item in graph.get(todo.pop(), []):
            if item not in seen:
                seen.add(item)
                todo.append(item)
    return seen


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--doc", required=True)
    ap.add_argument("--targets", required=True)
    args = ap.parse_args()
    built = build_graph(args.targets)
    doc, optional = doc_graph(args.doc)
    problems = []
    for name, items in sorted(built.items()):
        links = {i for i in items if i in built}
        if name not in doc:
            problems.append(f"target {name} (links {sorted(links)}) is not in the doc's targets block")
        elif {d for d in doc[name] if d in built} != links:
            problems.append(f"target {name}: the build links {sorted(links)}, the doc says {sorted(doc[name])}")
    for name in sorted(set(doc) - set(built)):
        if name not in optional:
            problems.append(f"the doc names {name}, which this build lacks, and no option (CONAV_WITH_...) for it")
    for reader in READERS:
        if reader in built:
            bad = sorted(closure(built, reader) & set(FORBIDDEN))
            if bad:
                problems.append(f"{reader} only reads or draws results, yet its link line has {bad}")
    for p in problems:
        print(p)
    print(f"{len(built)} targets checked, {len(problems)} problem(s)")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())

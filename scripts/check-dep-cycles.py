#!/usr/bin/env python3
"""Report cycles in the workspace's crate graph, dev-dependencies included.

`cargo metadata` lists each workspace crate's dependencies with their kind; a cycle through
a dev-dependency (crate A's tests use B, B depends on A) builds, but it is a loop in the
house: it is what issue 22 asks to remove. Exit 1 when there is a cycle, naming each.
"""
import json
import subprocess
import sys

meta = json.loads(
    subprocess.run(
        ["cargo", "metadata", "--format-version", "1", "--no-deps", "--offline"],
        check=True,
        capture_output=True,
        text=True,
    ).stdout
)
members = {p["name"] for p in meta["packages"]}
edges = {p["name"]: set() for p in meta["packages"]}
for p in meta["packages"]:
    for d in p["dependencies"]:
        if d["name"] in members and d["name"] != p["name"]:
            edges[p["name"]].add((d["name"], d.get("kind") or "normal"))

cycles = set()


def walk(start, node, path, kinds):
    for nxt, kind in sorted(edges[node]):
        if nxt == start:
            cyc = path + [nxt]
            # one rotation per cycle
            body = cyc[:-1]
            i = body.index(min(body))
            cycles.add((tuple(body[i:] + body[:i]), tuple(sorted(set(kinds + [kind])))))
        elif nxt not in path and len(path) < 12:
            walk(start, nxt, path + [nxt], kinds + [kind])


for m in sorted(members):
    walk(m, m, [m], [])
seen = set()
for body, kinds in sorted(cycles):
    if body in seen:
        continue
    seen.add(body)
    print("cycle: " + " -> ".join(body + (body[0],)) + "  (" + ", ".join(kinds) + ")")
if seen:
    sys.exit(1)
print("no dependency cycles (dev-dependencies included)")

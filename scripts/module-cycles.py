#!/usr/bin/env python3
"""Import circles between the files of each crate (issue 22: "the four circles").

A file's module path comes from its place under `src/` (`src/a/b.rs` and `src/a/b/mod.rs`
are `a::b`); a reference `crate::a::b::Item` (in a `use` or a path) or `super::x` names the
longest module path that exists. A circle is a strongly connected set of two or more files.
Test modules (`#[cfg(test)] mod tests` to the end of the file) are left out: a test may use
what it likes. Exit 1 when a circle exists (with each one listed), 0 otherwise.
"""
import pathlib
import re
import sys

root = pathlib.Path(__file__).resolve().parent.parent
circles = []
for src in sorted(root.glob("crates/*/src")):
    mods = {}
    for f in src.rglob("*.rs"):
        rel = f.relative_to(src).with_suffix("")
        parts = list(rel.parts)
        if parts[-1] == "mod":
            parts = parts[:-1]
        if parts in (["lib"], ["main"]):
            parts = []
        mods[tuple(parts)] = f
    # Items the crate root re-exports (`pub use a::b::{X, Y}` in lib.rs): `crate::X` is
    # a reference to the module that defines it.
    reexport = {}
    lib = mods.get(())
    if lib is not None:
        for path, items in re.findall(
            r"pub use ((?:\w+::)*\w+)::\{([^}]*)\}", lib.read_text()
        ):
            for item in items.split(","):
                name = item.strip().split(" as ")[-1].strip()
                if name:
                    reexport[name] = path.split("::")
        for path, name in re.findall(r"pub use ((?:\w+::)*\w+)::(\w+);", lib.read_text()):
            reexport[name] = path.split("::")
    edges = {m: set() for m in mods}
    for m, f in mods.items():
        text = f.read_text()
        cut = text.find("#[cfg(test)]\nmod tests")
        if cut >= 0:
            text = text[:cut]
        # Comments say nothing about dependencies.
        text = re.sub(r"//[^\n]*", "", text)
        refs = []
        for path in re.findall(r"\bcrate((?:::\w+)+)", text):
            refs.append(path.split("::")[1:])
        for path in re.findall(r"\bsuper((?:::\w+)+)", text):
            # `super` of a.b (file a/b.rs) is a.
            refs.append(list(m[:-1]) + path.split("::")[1:])
        # `use crate::{a, b::c}` groups.
        for group in re.findall(r"use crate::\{([^}]*)\}", text):
            for item in group.split(","):
                item = item.strip()
                if item:
                    refs.append(item.split("::"))
        for r in refs:
            if len(r) >= 1 and r[0] in reexport and tuple(r[:1]) not in mods:
                r = reexport[r[0]] + r[1:]
            for n in range(len(r), 0, -1):
                t = tuple(r[:n])
                if t in mods:
                    if t != m and t != ():
                        edges[m].add(t)
                    break
    # Tarjan's strongly connected components.
    index, low, on, stack, out = {}, {}, set(), [], []
    counter = [0]

    def visit(v):
        index[v] = low[v] = counter[0]
        counter[0] += 1
        stack.append(v)
        on.add(v)
        for w in edges[v]:
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            comp = []
            while True:
                w = stack.pop()
                on.discard(w)
                comp.append(w)
                if w == v:
                    break
            if len(comp) > 1:
                out.append(comp)

    sys.setrecursionlimit(10000)
    for v in mods:
        if v not in index:
            visit(v)
    crate = src.parent.name
    for comp in out:
        circles.append(f"{crate}: " + " <-> ".join(sorted("::".join(c) for c in comp)))

for c in circles:
    print(c)
print(f"{len(circles)} import circle(s)")
sys.exit(1 if circles else 0)

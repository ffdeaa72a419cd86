#!/usr/bin/env python3
"""Finds cycles between the modules of each crate of the workspace.

A module is a file of `src/` (`src/a/b.rs` and `src/a/b/mod.rs` are `a::b`). Module M
depends on module N when M's code names `crate::N...` or `super::...` resolving to N
(its `use` lines and paths in its code; comments and doc links are skipped). Dependencies
are compared at every level: two sibling modules (`a::x` and `a::y`, or `a` and `b`) form a
cycle when each reaches the other, counting what their submodules name. A module naming
its own descendants or ancestors is not a cycle (a parent re-exports or declares its
children; children use their parent's items).

Exits 1 and prints each cycle when there is one, 0 otherwise. Usage: module-cycles.py [ROOT];
`module-cycles.py --self-test` checks the checker on small made-up crates first (CI runs it).
"""
import os
import re
import sys
from collections import defaultdict

ROOT = os.path.join(os.path.dirname(__file__), "..")
CRATES = ["dataset", "localizer", "sim", "tools", "test-support"]
PATH = re.compile(r"\b(crate|super)((?:::[A-Za-z_][A-Za-z0-9_]*)+|::\{)")


def module_of(src, path):
    rel = os.path.relpath(path, src)[:-3].split(os.sep)
    if rel[-1] in ("mod", "lib", "main"):
        rel = rel[:-1]
    return tuple(rel)


def strip_comments(text):
    text = re.sub(r"/\*.*?\*/", "", text, flags=re.S)
    return "\n".join(l.split("//", 1)[0] for l in text.splitlines())


def targets(mod, is_mod_rs, text, known):
    """Module paths that `mod`'s text names (the longest known prefix of each path)."""
    out = set()
    for m in PATH.finditer(strip_comments(text)):
        head, tail = m.group(1), m.group(2)
        names = [n for n in tail.split("::") if n and n != "{"]
        if head == "crate":
            base = ()
        else:
            # `super` from a.rs or a/mod.rs of module a::b is a; repeated supers climb.
            base = mod[:-1]
            while names and names[0] == "super":
                base, names = base[:-1], names[1:]
        path = base + tuple(names)
        while path and path not in known:
            path = path[:-1]
        out.add(path)
    return out


def cycles(crate, root=None):
    src = os.path.join(root or ROOT, crate, "src")
    files = {}
    for d, _, fs in os.walk(src):
        for f in fs:
            if f.endswith(".rs"):
                p = os.path.join(d, f)
                files[module_of(src, p)] = p
    known = set(files) | {()}
    deps = defaultdict(set)
    for mod, p in files.items():
        deps[mod] = targets(mod, p.endswith("mod.rs"), open(p, encoding="utf-8").read(), known)
    found = []
    # Siblings under every parent: edges between child subtrees.
    parents = {m[:-1] for m in known if m}
    for parent in sorted(parents):
        kids = sorted({m[: len(parent) + 1] for m in known if len(m) > len(parent) and m[: len(parent)] == parent})
        edge = defaultdict(set)
        for m, ts in deps.items():
            if len(m) <= len(parent) or m[: len(parent)] != parent:
                continue
            a = m[: len(parent) + 1]
            for t in ts:
                if len(t) > len(parent) and t[: len(parent)] == parent:
                    b = t[: len(parent) + 1]
                    if b != a:
                        edge[a].add(b)
        # Strongly connected components (Tarjan) among the kids.
        index, low, stack, on, comps, n = {}, {}, [], set(), [], [0]

        def visit(v):
            index[v] = low[v] = n[0]
            n[0] += 1
            stack.append(v)
            on.add(v)
            for w in sorted(edge[v]):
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
                    comps.append(sorted(comp))

        for k in kids:
            if k not in index:
                visit(k)
        for comp in comps:
            found.append("%s: %s" % (crate, " <-> ".join("::".join(c) for c in comp)))
    return found


def self_test():
    """The checker finds a cycle through a grandchild and a `super::` path, and none where a
    parent and its child name each other."""
    import tempfile

    def tree(files):
        d = tempfile.mkdtemp()
        for path, text in files.items():
            p = os.path.join(d, "c", "src", path)
            os.makedirs(os.path.dirname(p), exist_ok=True)
            with open(p, "w", encoding="utf-8") as f:
                f.write(text)
        return d

    cyc = tree({
        "lib.rs": "mod a; mod b;",
        "a/mod.rs": "mod x; // crate::b in a comment is no dependency",
        "a/x.rs": "use crate::b::Thing;",
        "b.rs": "pub struct Thing; fn f() { super::a::g() }",
    })
    found = cycles("c", cyc)
    assert found == ["c: a <-> b"], found
    ok = tree({
        "lib.rs": "pub mod a; pub use a::x::Y;",
        "a/mod.rs": "pub mod x; pub use x::Y; pub fn g() {}",
        "a/x.rs": "pub struct Y; fn f() { super::g(); crate::a::g() }",
    })
    assert cycles("c", ok) == [], cycles("c", ok)


def main():
    sys.setrecursionlimit(10000)
    if sys.argv[1:] == ["--self-test"]:
        self_test()
    elif sys.argv[1:]:
        global ROOT
        ROOT = sys.argv[1]
    found = [c for crate in CRATES for c in cycles(crate)]
    for c in found:
        print("module cycle in " + c)
    return 1 if found else 0


if __name__ == "__main__":
    sys.exit(main())

"""Module-level circles from cargo-modules' item graph: every "uses" edge of
`cargo modules dependencies --package smartbeam --lib --no-externs --no-sysroot` (the DOT
file given) projected onto the modules that hold its two items. An item
counts in the module of its type, so a method counts in the module that defines its struct,
wherever its `impl` is (cargo-modules 0.27; its own `--acyclic` also stops at a struct and
its methods, which is why this projection exists).

    cargo modules dependencies --package smartbeam --lib --no-externs --no-sysroot > g.dot
    python3 scripts/cargo_modules_cycles.py g.dot
"""
import re, sys

from module_graph import sccs
dot = open(sys.argv[1]).read()
mods = set(m.group(1) for m in re.finditer(r'^\s*"([^"]+)" \[label="(?:pub(?:\([^)]*\))? )?mod\|', dot, flags=re.M))
mods.add('smartbeam')
def module_of(path):
    while path not in mods:
        if '::' not in path: return path
        path = path.rsplit('::', 1)[0]
    return path
edges = {}
for m in re.finditer(r'^\s*"([^"]+)" -> "([^"]+)" \[label="uses"', dot, flags=re.M):
    a, b = module_of(m.group(1)), module_of(m.group(2))
    if a != b: edges.setdefault(a, set()).add(b)
out = sccs(sorted(mods), edges)
print("modules:", len(mods), "module-level cycles (cargo-modules uses edges):", len(out))
for comp in out: print("  ", " <-> ".join(x.replace('smartbeam::', '') for x in comp))

"""The layering of src/: the module graph from every `crate::` and `super::` path of every
file (tests aside), its cycles (strongly connected components) at file and folder level,
and every import from a lower layer to a higher one (the layers below, bottom first, as in
ARCHITECTURE.md). Exits 1 on a cycle, an upward import or a module in no layer.

    python3 scripts/check_layers.py [src] [--edges]
"""
import os, re, sys

from module_graph import sccs

root = sys.argv[1] if len(sys.argv) > 1 else 'src'
mods = {}
for d, _, fs in os.walk(root):
    for f in fs:
        if not f.endswith('.rs'): continue
        p = os.path.join(d, f); rel = os.path.relpath(p, root)[:-3].split(os.sep)
        if rel[-1] in ('mod', 'lib', 'main'): rel = rel[:-1]
        if rel and rel[-1] == 'tests': continue
        if '/tests/' in p or p.endswith('/tests.rs'): continue
        mods['::'.join(rel)] = p
def resolve(path):
    parts = path.split('::')
    while parts:
        m = '::'.join(parts)
        if m in mods: return m
        parts = parts[:-1]
    return ''
edges = {}
for m, p in mods.items():
    s = open(p).read()
    s = re.sub(r'//[^\n]*', '', s)
    # a visibility restriction, `pub(in crate::a::b)`, names a module but imports nothing
    s = re.sub(r'pub\(in [^)]*\)', 'pub', s)
    # an inline test module's `super::` is the file itself: leave the tests out
    s = re.split(r'#\[cfg\(test\)\]\s*mod \w+ \{', s)[0]
    targets = set()
    for mm in re.finditer(r'crate::([a-z_0-9]+(?:::[a-z_0-9]+)*)(::\{([^}]*)\})?', s):
        base = mm.group(1)
        if mm.group(3):
            for item in mm.group(3).split(','):
                item = item.strip().split(' ')[0]
                t = resolve(base + '::' + item) if item and item != 'self' else resolve(base)
                targets.add(t)
        else:
            targets.add(resolve(base))
    # super:: paths: to a sibling module (`super::plant::Plant`), or to the parent itself
    # (`super::*`, `super::Plant` re-exported there): a child that takes items from the
    # mod.rs that declares it and imports from it is a (hidden) circle too.
    parent = m.rsplit('::', 1)[0] if '::' in m else ''
    for mm in re.finditer(r'\bsuper::(\*|\{[^}]*\}|[A-Za-z_0-9]+)', s):
        names = [x.strip().split(' ')[0] for x in mm.group(1).strip('{}').split(',')]
        for name in names:
            if not name:
                continue
            target = (parent + '::' if parent else '') + name
            targets.add(target if target in mods else (parent if parent in mods else resolve(target)))
    targets.discard(m); targets.discard('')
    # a module's own `use child::…` lines count (re-exports too); the `mod child;`
    # declarations are not imports
    for mm in re.finditer(r'^\s*(?:pub(?:\([a-z]+\))? )?use ([a-z_0-9]+)::', s, flags=re.M):
        child = m + '::' + mm.group(1) if m else mm.group(1)
        if child in mods:
            targets.add(child)
    edges[m] = targets
top = lambda m: m.split('::')[0]
tadj = {}
for m, ts in edges.items():
    for t in ts:
        if top(t) != top(m): tadj.setdefault(top(m), set()).add(top(t))
print("files:", len(mods))
fc = sccs(list(mods), edges)
print("file-level cycles:", len(fc))
for c in fc: print("  ", " <-> ".join(c))
tc = sccs(sorted({top(m) for m in mods}), tadj)
print("folder-level cycles:", len(tc))
for c in tc: print("  ", " <-> ".join(c))
if '--edges' in sys.argv:
    for a in sorted(tadj): print(a, '->', ', '.join(sorted(tadj[a])))
LAYERS = [
    ['error', 'quantity', 'text'],
    ['numeric'],
    ['material', 'support', 'laminate', 'element', 'budget', 'dynamics'],
    ['model', 'analytical'],
    ['control'],
    ['analysis'],
    ['case'],
    ['runs'],
    ['study'],
    ['report'],
    ['cli', 'main', ''],
]
level = {n: i for i, names in enumerate(LAYERS) for n in names}
upward = [(a, b) for a in tadj for b in tadj[a] if level.get(b, -1) > level.get(a, 99)]
print("upward imports (folder level):", len(upward))
for a, b in sorted(upward): print("  ", a, "->", b)
unknown = sorted({top(m) for m in mods} - set(level))
if unknown: print("modules not in a layer:", unknown)
sys.exit(1 if fc or tc or upward or unknown else 0)

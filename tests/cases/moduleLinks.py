#!/usr/bin/env python3
"""lib/CMakeLists.txt's declared links against lib/'s includes.

Each module's `#include "<module>/..."` lines name the modules it uses. Every module it
uses must be reachable through its declared spindrift_* links (else it builds only by
luck of link order), and every module it links directly must be one it includes (else the
link is dead weight, and a reader is misled about what depends on what).

Usage: moduleLinks.py SOURCEDIR
"""
import os
import re
import sys

source = sys.argv[1]
lib = os.path.join(source, "lib")
text = open(os.path.join(lib, "CMakeLists.txt")).read()
links = {}
for m in re.finditer(r"spindrift_module\((\w+)\s+DEPS([^)]*)\)", text):
    links[m.group(1)] = set(re.findall(r"spindrift_(\w+)", m.group(2)))
modules = set(links)
uses = {}
for module in modules:
    used = set()
    for root, _, files in os.walk(os.path.join(lib, module)):
        for f in files:
            if f.endswith((".h", ".cpp")):
                for inc in re.findall(r'#include "(\w+)/', open(os.path.join(root, f)).read()):
                    if inc in modules and inc != module:
                        used.add(inc)
    uses[module] = used


def reachable(module):
    seen, todo = set(), list(links[module])
    while todo:
        m = todo.pop()
        if m not in seen:
            seen.add(m)
            todo.extend(links.get(m, ()))
    return seen


failures = 0
for module in sorted(modules):
    missing = uses[module] - reachable(module)
    dead = links[module] - uses[module]
    ok = not missing and not dead
    failures += 0 if ok else 1
    print("%s: %s links %s, includes %s%s%s" % (
        "ok" if ok else "FAIL", module, sorted(links[module]), sorted(uses[module]),
        "; not linked: %s" % sorted(missing) if missing else "",
        "; linked, not included: %s" % sorted(dead) if dead else ""))
print("%d passed, %d failed" % (len(modules) - failures, failures))
sys.exit(1 if failures else 0)

#!/usr/bin/env python3
"""@brief Fails if a module depends on one it must not (by what it links or by what its files include).

Usage: check_module_layering.py MODULE_GRAPH SOURCE_DIR    (MODULE_GRAPH: build/module_graph.txt, written by CMake)
       check_module_layering.py --self-test

The rules (docs/architecture.md, "Arrows that point one way"):
  1. The module graph has no cycle.
  2. The real-robot path never depends on the simulator: no engine module but `simrig` reaches `sim`, and no engine
     module reaches `simrig` (only programs, widgets and tests use the simulator).
  3. The engine never depends on the widgets.
  4. Widget modules: `widgets_view` depends on no other widget module; `widgets_scan` and `widgets_annotation` on
     `widgets_view` only (never on each other); `widgets` (the main window) may use them all.
  5. A file of module M includes headers of M and of the modules M reaches by linking, nothing else: an include
     cannot go around the link graph.
"""
import pathlib
import re
import sys
import tempfile

SIMULATOR = {"sim", "simrig"}
WIDGET_RULES = {  # widget module -> the widget modules it may reach
    "widgets_view": set(),
    "widgets_scan": {"widgets_view"},
    "widgets_annotation": {"widgets_view"},
}
INCLUDE = re.compile(r'^\s*#\s*include\s*"((?:engine|widgets)/[^"]+)"', re.M)


def read_graph(path):
    """{module: (layer, folder, {direct deps}, {its .cpp files, relative to the folder})}"""
    graph = {}
    for line in pathlib.Path(path).read_text().splitlines():
        if not line.strip():
            continue
        head, _, rest = line.partition(":")
        deps, _, sources = rest.partition("|")
        layer, module, folder = head.split()
        graph[module] = (layer, folder, set(deps.split()), set(sources.split()))
    return graph


def closure(graph, module):
    seen, todo = set(), list(graph[module][2])
    while todo:
        dep = todo.pop()
        if dep in seen or dep not in graph:
            continue
        seen.add(dep)
        todo.extend(graph[dep][2])
    return seen


def find_cycle(graph):
    state = {}

    def visit(module, path):
        state[module] = "open"
        for dep in sorted(graph[module][2]):
            if dep not in graph:
                continue
            if state.get(dep) == "open":
                return path + [module, dep]
            if dep not in state:
                found = visit(dep, path + [module])
                if found:
                    return found
        state[module] = "done"
        return None

    for module in sorted(graph):
        if module not in state:
            found = visit(module, [])
            if found:
                return found
    return None


def owner_of(graph, relative_file):
    """The module a file belongs to: the deepest module folder that holds it; where a folder has several modules
    (rosbridge and its C++17 ros_client), the one whose sources hold the file's .cpp, else the one named after the
    folder."""
    best = []
    for module, (_, folder, _, _) in graph.items():
        if relative_file.startswith(folder + "/"):
            if not best or len(folder) > len(graph[best[0]][1]):
                best = [module]
            elif len(folder) == len(graph[best[0]][1]):
                best.append(module)
    if len(best) <= 1:
        return best[0] if best else None
    folder = graph[best[0]][1]
    stem = pathlib.PurePosixPath(relative_file[len(folder) + 1:]).with_suffix(".cpp").as_posix()
    for module in best:
        if stem in graph[module][3]:
            return module
    named = [m for m in best if m == pathlib.PurePosixPath(folder).name]
    return named[0] if named else sorted(best)[0]


def problems(graph, source_dir):
    out = []
    cycle = find_cycle(graph)
    if cycle:
        out.append("the module graph has a cycle: " + " -> ".join(cycle))
        return out
    reach = {m: closure(graph, m) for m in graph}
    for module, (layer, _, _, _) in sorted(graph.items()):
        if layer == "engine":
            if module != "simrig" and "sim" in reach[module] and module != "sim":
                out.append(f"engine module '{module}' depends on the simulator 'sim' "
                           f"(through: {', '.join(sorted(d for d in graph[module][2] if d == 'sim' or 'sim' in reach[d]))})")
            if "simrig" in reach[module]:
                out.append(f"engine module '{module}' depends on 'simrig'; only programs, widgets and tests may")
            widgets = sorted(d for d in reach[module] if graph[d][0] == "widgets")
            if widgets:
                out.append(f"engine module '{module}' depends on widget modules {widgets}")
        elif module in WIDGET_RULES:
            extra = sorted(d for d in reach[module] if graph[d][0] == "widgets" and d not in WIDGET_RULES[module])
            if extra:
                out.append(f"widget module '{module}' depends on {extra}; it may use only {sorted(WIDGET_RULES[module])}")
    # Rule 5: includes follow the link graph.
    folder_of = {m: f for m, (_, f, _, _) in graph.items()}
    for module, folder in sorted(folder_of.items()):
        root = pathlib.Path(source_dir) / folder
        for file in sorted(root.rglob("*")):
            if file.suffix not in (".h", ".cpp") or not file.is_file():
                continue
            relative = file.relative_to(source_dir).as_posix()
            if owner_of(graph, relative) != module:
                continue  # a sub-folder that is a module of its own
            for header in INCLUDE.findall(file.read_text(errors="replace")):
                target = owner_of(graph, header)
                if target is None or target == module or target in reach[module]:
                    continue
                out.append(f"{relative} includes {header} (module '{target}') but '{module}' does not link it")
    return out


def self_test():
    with tempfile.TemporaryDirectory() as tmp:
        root = pathlib.Path(tmp)
        for folder in ("engine/core", "engine/sim", "engine/devices", "engine/simrig"):
            (root / folder).mkdir(parents=True)
        (root / "engine/core/a.h").write_text("#pragma once\n")
        (root / "engine/devices/d.cpp").write_text('#include "engine/core/a.h"\n#include "engine/simrig/r.h"\n')
        graph_file = root / "graph.txt"
        graph_file.write_text("engine core engine/core: | \nengine sim engine/sim: core |\n"
                              "engine devices engine/devices: core sim | d.cpp\nengine simrig engine/simrig: sim devices |\n")
        found = problems(read_graph(graph_file), root)
        expected = ["engine module 'devices' depends on the simulator 'sim'",
                    "engine/devices/d.cpp includes engine/simrig/r.h"]
        missing = [e for e in expected if not any(p.startswith(e) for p in found)]
        graph_file.write_text("engine core engine/core: devices |\nengine devices engine/devices: core |\n")
        if missing or not any("cycle" in p for p in problems(read_graph(graph_file), root)):
            print("self-test FAILED: not detected:", missing or ["a cycle"], "found:", found)
            return 1
    print("self-test: a simulator dependency, an include around the link graph and a cycle are detected")
    return 0


def main(argv):
    if argv[1:] == ["--self-test"]:
        return self_test()
    if len(argv) != 3:
        print(__doc__.split("\n\n")[1])
        return 2
    graph = read_graph(argv[1])
    if "sim" not in graph or "devices" not in graph:
        print(f"FAIL: {argv[1]} lists {len(graph)} modules, not the engine's: nothing meaningful to check")
        return 1
    found = problems(graph, argv[2])
    for line in found:
        print("FAIL:", line)
    if not found:
        print(f"ok: {len(graph)} modules, no cycle, the real-robot path is free of the simulator, includes follow links")
    return 1 if found else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))

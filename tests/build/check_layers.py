#!/usr/bin/env python3
"""The build's layer targets follow the includes (docs/architecture.md, "Layers").

Reads the declarations CMake wrote (rearrange_layers.json: per layer the layers it links and its
public and private third-party libraries) and the sources, and checks:
- every layer a file includes ("rearrange/<layer>/..." or an internal "<layer>/...") is reachable through the declared links,
  and every declared link is included by some file of the layer (no link the code does not use);
- the links form no cycle;
- a third-party header is included only where its library is declared: a public header
  (include/rearrange/<layer>) only with a PUBLIC library of the layer or of a layer below it,
  a source also with the layer's PRIVATE ones;
- the generic branch (roadmap, mcr, space, primitives, planners) reaches none of the arm's
  layers, so it links no FCL, assimp, urdfdom, tinyxml, yaml-cpp or OMPL.
Exit 0 when all hold, 1 with one line per violation.
"""
import json
import pathlib
import re
import sys

THIRD_PARTY = {  # include prefix -> CMake target
    "fcl/": "fcl",
    "assimp/": "assimp::assimp",
    "urdf_model/": "urdfdom::urdfdom_model",
    "urdf_parser/": "urdfdom::urdfdom_model",
    "tinyxml": "rearrange_deps::tinyxml",
    "yaml-cpp/": "yaml-cpp",
    "ompl/": "rearrange_deps::ompl",
    "nlohmann/": "nlohmann_json::nlohmann_json",
    "boost/graph/": "Boost::graph",
}
GENERIC = ["roadmap", "mcr", "space", "primitives", "planners"]
ARM_BRANCH = ["geometry", "world", "robot", "collision", "arm"]


def below(layers, name):
    """Every layer `name` reaches through its declared links."""
    seen, todo = set(), list(layers[name]["layers"])
    while todo:
        layer = todo.pop()
        if layer not in seen:
            seen.add(layer)
            todo.extend(layers[layer]["layers"])
    return seen


def main(source_dir, layers_json):
    root = pathlib.Path(source_dir)
    layers = json.loads(pathlib.Path(layers_json).read_text())
    problems = []
    for name, layer in layers.items():
        reach = below(layers, name)
        if name in reach:
            problems.append(f"{name}: its links form a cycle")
            continue
        public_ok = set(layer["public"])
        for other in reach:
            public_ok |= set(layers[other]["public"])
        files = [(p, True) for p in (root / "include/rearrange" / name).rglob("*.hpp")]
        files += [(p, False) for p in (root / "src" / name).rglob("*") if p.suffix in (".cpp", ".hpp")]
        included = set()
        for path, public in files:
            text = path.read_text()
            # Public headers as "rearrange/<layer>/...", internal ones (src/) as "<layer>/...".
            for other in re.findall(r'#include\s+"(?:rearrange/)?(\w+)/', text):
                if other == name or other not in layers:
                    continue
                included.add(other)
                if other not in reach:
                    problems.append(f"{path.relative_to(root)}: includes layer {other}, "
                                    f"which {name} does not link")
            allowed = public_ok if public else public_ok | set(layer["private"])
            for header in re.findall(r"#include\s+<([^>]+)>", text):
                for prefix, target in THIRD_PARTY.items():
                    if header.startswith(prefix) and target not in allowed:
                        problems.append(f"{path.relative_to(root)}: includes <{header}> but "
                                        f"{target} is not a {'PUBLIC ' if public else ''}"
                                        f"library of {name} or below")
        for linked in layer["layers"]:
            if linked not in included:
                problems.append(f"{name}: links layer {linked}, which none of its files includes")
    for name in GENERIC:
        reached = below(layers, name) & set(ARM_BRANCH)
        if reached:
            problems.append(f"{name}: the generic branch reaches the arm's layers {sorted(reached)}")
    for problem in problems:
        print(problem)
    return 1 if problems else 0


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit("usage: check_layers.py SOURCE_DIR rearrange_layers.json")
    sys.exit(main(sys.argv[1], sys.argv[2]))

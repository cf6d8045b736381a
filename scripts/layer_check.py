#!/usr/bin/env python3
"""The engine's layers point one way (granular/CMakeLists.txt, docs/architecture.md).

    layer_check.py          exit 1 naming every include that points upwards

Every file under granular/<layer>/ may include headers of its own layer and of the layers below it,
never above: simd < model < kernels < engine < observe < io < protocols < workflow < cli. common/
includes nothing of granular/ or slider/. Run by ctest (label docs).
"""
import os
import re
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
ORDER = ["simd", "model", "kernels", "engine", "observe", "io", "protocols", "workflow", "cli"]
INCLUDE = re.compile(r'^\s*#\s*include\s+"([^"]+)"', re.M)


def main():
    bad = []
    for layer in ORDER:
        d = os.path.join(ROOT, "granular", layer)
        if not os.path.isdir(d):
            bad.append(f"granular/{layer}/ is missing")
            continue
        for name in sorted(os.listdir(d)):
            if not name.endswith((".hpp", ".cpp")):
                continue
            for inc in INCLUDE.findall(open(os.path.join(d, name)).read()):
                if not inc.startswith("granular/"):
                    if inc.startswith("slider/"):
                        bad.append(f"granular/{layer}/{name} includes {inc} (the other model)")
                    continue
                parts = inc.split("/")
                target = parts[1] if len(parts) > 2 else None
                if target not in ORDER:
                    bad.append(f"granular/{layer}/{name} includes {inc}: not a layer's header")
                elif ORDER.index(target) > ORDER.index(layer):
                    bad.append(f"granular/{layer}/{name} includes {inc}: {target} is above {layer}")
    top = [f for f in os.listdir(os.path.join(ROOT, "granular")) if f.endswith((".hpp", ".cpp"))]
    bad += [f"granular/{f} is outside the layers" for f in top]
    for dp, _, fn in os.walk(os.path.join(ROOT, "common")):
        for name in fn:
            if name.endswith((".hpp", ".cpp")):
                for inc in INCLUDE.findall(open(os.path.join(dp, name)).read()):
                    if inc.startswith(("granular/", "slider/")):
                        bad.append(f"{os.path.relpath(os.path.join(dp, name), ROOT)} includes {inc}: common/ is below both models")
    for b in bad:
        print("layer_check:", b, file=sys.stderr)
    if not bad:
        print(f"layer_check: {len(ORDER)} layers, every include points down")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())

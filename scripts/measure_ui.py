"""Issue 23's viewer numbers: ViewerApp's lines and methods (target <= 400 and <= 25), its
forwarding properties, and the function-level imports in app/ui (target: only those that
must wait for a GL or window choice, each with its reason on the line after the noqa).

    .venv/bin/python scripts/measure_ui.py [ROOT]       ROOT: a checkout (default: this one)
"""

from __future__ import annotations

import ast
import sys
from pathlib import Path


def main() -> None:
    root = Path(sys.argv[1]) if len(sys.argv) > 1 else Path(__file__).resolve().parents[1]
    tree = ast.parse((root / "app/ui/app.py").read_text(encoding="utf-8"))
    for node in tree.body:
        if isinstance(node, ast.ClassDef) and node.name == "ViewerApp":
            methods = [m for m in node.body if isinstance(m, ast.FunctionDef)]
            forwards = [m for m in node.body if isinstance(m, ast.Assign)
                        and isinstance(m.value, ast.Call)
                        and getattr(m.value.func, "id", "") == "property"]
            print(f"ViewerApp: {node.end_lineno - node.lineno + 1} lines, {len(methods)} "
                  f"methods, {len(forwards)} forwarding properties")
    total = reasoned = 0
    for path in sorted((root / "app/ui").rglob("*.py")):
        text = path.read_text(encoding="utf-8")
        lines = text.splitlines()
        found = []
        for f in ast.walk(ast.parse(text)):
            if isinstance(f, ast.FunctionDef | ast.AsyncFunctionDef):
                for s in ast.walk(f):
                    if isinstance(s, ast.Import | ast.ImportFrom):
                        line = " ".join(lines[s.lineno - 1:s.end_lineno])
                        comment = line.split("#", 1)[1] if "#" in line else ""
                        for word in ("noqa:", "PLC0415", "F401", ","):
                            comment = comment.replace(word, "")
                        found.append(len(comment.strip()) > 3)
        if found:
            total, reasoned = total + len(found), reasoned + sum(found)
            print(f"  {path.relative_to(root)}: {len(found)} ({sum(found)} with a reason)")
    print(f"function-level imports in app/ui: {total} ({reasoned} with a reason on the line)")


if __name__ == "__main__":
    main()

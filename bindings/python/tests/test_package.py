"""The coop package's module graph: no import circles (issue 33's hygiene). A library module
must not import a command line's private parts, and two modules must not import each other,
at the top or inside a function."""

import ast
import pathlib

PACKAGE = pathlib.Path(__file__).resolve().parents[1] / "coop"


def _imports(path):
    """The coop modules `path` imports (`from . import a, b`, `from .a import x`), anywhere."""
    out = set()
    for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
        if isinstance(node, ast.ImportFrom) and node.level == 1:
            if node.module:
                out.add(node.module.split(".")[0])
            else:
                out.update(a.name for a in node.names)
    return {m for m in out if (PACKAGE / f"{m}.py").is_file()}


def test_the_modules_import_no_circle():
    # Mutation caught: analysis_figures taking data_uri from coop.report again (report imports
    # analysis_figures), or coop.view reaching into coop.plot (plot imports view).
    graph = {p.stem: _imports(p) for p in PACKAGE.glob("*.py") if p.stem != "__init__"}
    assert graph["report"] and graph["plot"], graph  # the parser sees the imports

    def cycle_from(start):
        stack, seen = [(start, [start])], set()
        while stack:
            node, path = stack.pop()
            for nxt in graph.get(node, ()):
                if nxt == start:
                    return path + [start]
                if nxt not in seen:
                    seen.add(nxt)
                    stack.append((nxt, path + [nxt]))
        return None

    cycles = [c for c in (cycle_from(m) for m in graph) if c]
    assert not cycles, " ; ".join(" -> ".join(c) for c in cycles)

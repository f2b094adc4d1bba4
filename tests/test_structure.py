"""The house stays readable (issue 18): no class over 300 lines and no function over 80 in
the product's packages, no import circle among its modules, and the library never imports
the command line or the chat. Read from the code's own imports and definitions (ast)."""
from __future__ import annotations

import ast
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
AREAS = ("dialog_agent", "nlu_data", "training", "cli")
TOP = {"dialog_agent", "nlu_data", "training", "cli", "prompts"}
MAX_CLASS, MAX_FUNCTION = 300, 80


def _module(path: Path) -> str:
    parts = list(path.relative_to(ROOT).with_suffix("").parts)
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def _files() -> list[Path]:
    return [p for area in AREAS for p in sorted((ROOT / area).rglob("*.py"))]


def _imports(path: Path, tree: ast.AST, modules: set[str]) -> set[str]:
    """The project modules `path` imports, at module level or inside functions."""
    own = _module(path)
    package = own if path.name == "__init__.py" else own.rpartition(".")[0]
    found = set()
    for node in ast.walk(tree):
        names: list[str] = []
        if isinstance(node, ast.Import):
            names = [alias.name for alias in node.names]
        elif isinstance(node, ast.ImportFrom):
            base = node.module or ""
            if node.level:
                up = package.split(".")[: len(package.split(".")) - node.level + 1]
                base = ".".join(up + ([base] if base else []))
            names = [base] + [f"{base}.{alias.name}" for alias in node.names]
        for name in names:
            if name.split(".")[0] not in TOP:
                continue
            while name and name not in modules:
                name = name.rpartition(".")[0]
            if name and name != own:
                found.add(name)
    return found


def _graph() -> dict[str, set[str]]:
    files = _files()
    modules = {_module(p) for p in files}
    return {_module(p): _imports(p, ast.parse(p.read_text(), str(p)), modules) for p in files}


def test_no_class_or_function_is_too_long_to_read():
    long = []
    for path in _files():
        for node in ast.walk(ast.parse(path.read_text(), str(path))):
            size = (node.end_lineno or node.lineno) - node.lineno + 1 if hasattr(node, "lineno") else 0
            if isinstance(node, ast.ClassDef) and size > MAX_CLASS:
                long.append(f"class {path.relative_to(ROOT)}:{node.lineno} {node.name} ({size} lines)")
            if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)) and size > MAX_FUNCTION:
                long.append(f"function {path.relative_to(ROOT)}:{node.lineno} {node.name} ({size} lines)")
    assert not long, long


def test_the_library_never_imports_the_command_line_or_the_chat():
    upward = [f"{m} -> {d}" for m, deps in _graph().items() if m.startswith("dialog_agent")
              for d in deps if d.startswith("cli")
              or (d.startswith("dialog_agent.chat") and not m.startswith("dialog_agent.chat"))]
    assert not upward, upward


def test_no_import_circle():
    graph = _graph()
    # A package's __init__ importing its own submodules is no circle.
    edges = {m: {d for d in deps if not d.startswith(m + ".")} for m, deps in graph.items()}
    circles, state = [], {}

    def visit(node: str, path: list[str]) -> None:
        state[node] = "open"
        for dep in sorted(edges.get(node, ())):
            if state.get(dep) == "open":
                circles.append(path[path.index(dep):] + [dep])
            elif dep not in state:
                visit(dep, path + [dep])
        state[node] = "done"

    for module in sorted(edges):
        if module not in state:
            visit(module, [module])
    assert not circles, circles

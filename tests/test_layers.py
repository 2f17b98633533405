"""The layer rule of :mod:`qsdc_ros.layers` and the absence of import circles, read from the source.

Every ``qsdc_ros/**/*.py`` is parsed with :mod:`ast` (nothing is imported) into its imports: at the module's
top (module body, class bodies, ``if``/``try`` blocks) or inside a function. Three rules:

(a) a module imports no module of a higher layer, at the top or in a function;
(b) the modules' imports (top and function level alike, and the package ``__init__`` each import runs) form
    no circle;
(c) an import inside a function is of a :data:`~qsdc_ros.layers.LAZY` module, or of a module of ours whose
    top-level imports reach one.

And the size rule: no function or method of ``qsdc_ros/`` or ``testbed/`` is longer than :data:`MAX_FUNCTION_LINES`.
"""

from __future__ import annotations

import ast
import itertools
import re
from dataclasses import dataclass
from pathlib import Path

from qsdc_ros.layers import LAYERS, is_lazy, layer_of

ROOT = Path(__file__).resolve().parent.parent

# Allow-lists of what the ros/ and front-end rewrites (helpers C and B, branches h18-ros and h18-cli) remove;
# the integration deletes them. An entry that no longer matches anything fails the check, so they only shrink.

#: import circles left out of rule (b): (importer, imported); none
ROS_CIRCLES_PENDING: frozenset = frozenset()
#: function-level imports left out of rule (c): (importer, imported); none
ROS_FUNCTION_IMPORTS_PENDING: frozenset = frozenset()
#: front-end modules whose every function-level import rule (c) leaves alone (console.py's entry points move to
#: the node modules' main())
FRONT_END_PENDING = frozenset({"qsdc_ros.demo"})

#: the longest a function or method may be, in lines from its ``def`` to its last line (docstring included)
MAX_FUNCTION_LINES = 80
#: (file, qualified name) of the functions the size rule leaves alone (none now); an entry that is no longer too
#: long fails the check, so this only shrinks
LONG_FUNCTIONS_PENDING: frozenset = frozenset()

RULE_A = "rule (a): imports only from its own layer or below, qsdc_ros/layers.py"
RULE_B = "rule (b): no import circles"
RULE_C = "rule (c): in a function, only a LAZY module of qsdc_ros/layers.py or one of ours importing one at its top"


@dataclass(frozen=True)
class Import:
    """One imported module: ``target`` is a module of ours (a key of the module table) or a third-party name."""

    importer: str
    target: str
    line: int
    in_function: bool


def module_table(root: Path) -> dict[str, Path]:
    """Dotted name -> file of every module under ``root/qsdc_ros`` (a package by its ``__init__.py``)."""
    out = {}
    for path in sorted((root / "qsdc_ros").rglob("*.py")):
        parts = list(path.relative_to(root).with_suffix("").parts)
        if parts[-1] == "__init__":
            parts.pop()
        out[".".join(parts)] = path
    return out


def _ours(name: str, modules) -> str | None:
    """The module of ours that ``name`` names, or its longest prefix that is one (``qsdc_ros.x.attr``)."""
    while name:
        if name in modules:
            return name
        name = name.rpartition(".")[0]
    return None


def read_imports(root: Path, modules: dict[str, Path]) -> list[Import]:
    """Every import statement of every module, resolved to the modules it names."""
    out = []
    for module, path in modules.items():
        package = module if path.name == "__init__.py" else module.rpartition(".")[0]

        def add(name: str, node, in_function: bool) -> None:
            ours = _ours(name, modules) if name == "qsdc_ros" or name.startswith("qsdc_ros.") else None
            out.append(Import(module, ours or name, node.lineno, in_function))

        def visit(node, in_function: bool) -> None:
            for child in ast.iter_child_nodes(node):
                if isinstance(child, ast.Import):
                    for alias in child.names:
                        add(alias.name, child, in_function)
                elif isinstance(child, ast.ImportFrom):
                    if child.level:
                        base = package.split(".")[:len(package.split(".")) - child.level + 1]
                        source = ".".join(base + ([child.module] if child.module else []))
                    else:
                        source = child.module
                    if source == "__future__":
                        continue
                    submodules = [f"{source}.{a.name}" for a in child.names if f"{source}.{a.name}" in modules]
                    if len(submodules) < len(child.names):  # names that are not modules come from source itself
                        add(source, child, in_function)
                    for name in submodules:
                        add(name, child, in_function)
                visit(child, in_function or isinstance(child, (ast.FunctionDef, ast.AsyncFunctionDef, ast.Lambda)))

        visit(ast.parse(path.read_text(), str(path)), False)
    return out


def _runs(imp: Import, modules) -> list[str]:
    """The modules of ours an import runs: its target and the target's packages the importer is not inside."""
    if imp.target not in modules:
        return []
    parts = imp.target.split(".")
    chain = [".".join(parts[:k]) for k in range(1, len(parts) + 1)]
    return [m for m in chain if m != imp.importer and not imp.importer.startswith(m + ".")]


def _where(imp: Import, modules, root: Path) -> str:
    return f"{modules[imp.importer].relative_to(root)}:{imp.line}"


def _cycles(graph: dict[str, dict[str, Import]]) -> list[list[str]]:
    """One circle through each strongly connected component of more than one module (Tarjan, iteratively)."""
    index, low, stack, on_stack, found = {}, {}, [], set(), []
    for start in sorted(graph):
        if start in index:
            continue
        work = [(start, iter(sorted(graph[start])))]
        index[start] = low[start] = len(index)
        stack.append(start)
        on_stack.add(start)
        while work:
            node, children = work[-1]
            for child in children:
                if child not in index:
                    index[child] = low[child] = len(index)
                    stack.append(child)
                    on_stack.add(child)
                    work.append((child, iter(sorted(graph.get(child, {})))))
                    break
                if child in on_stack:
                    low[node] = min(low[node], index[child])
            else:
                work.pop()
                if work:
                    low[work[-1][0]] = min(low[work[-1][0]], low[node])
                if low[node] == index[node]:
                    component = set()
                    while True:
                        member = stack.pop()
                        on_stack.discard(member)
                        component.add(member)
                        if member == node:
                            break
                    if len(component) > 1:
                        found.append(_circle_in(graph, component))
    return found


def _circle_in(graph, component: set[str]) -> list[str]:
    """A shortest circle from the component's first module back to it, within the component."""
    first = min(component)
    paths, seen = [[first]], {first}
    while paths:
        path = paths.pop(0)
        for nxt in sorted(graph.get(path[-1], {})):
            if nxt == first:
                return [*path, first]
            if nxt in component and nxt not in seen:
                seen.add(nxt)
                paths.append([*path, nxt])
    raise AssertionError(f"no circle in {component}")


def check(root: Path, allowed_edges=frozenset(), allowed_lazy=frozenset(), lazy_modules=frozenset()) -> list[str]:
    """Every breach of rules (a), (b), (c) in ``root/qsdc_ros``, one line each naming file, line and rule.

    ``allowed_edges``: (importer, imported) pairs left out of the circle search; ``allowed_lazy``: (importer,
    imported) pairs and ``lazy_modules``: importers, whose function-level imports rule (c) lets pass. Each entry
    must still match an import (else it is reported as stale).
    """
    modules = module_table(root)
    imports = read_imports(root, modules)
    problems = []
    for module in modules:
        if layer_of(module) is None:
            problems.append(f"{modules[module].relative_to(root)}: {module} is in no layer of qsdc_ros/layers.py")

    # (a) downward only
    for imp in imports:
        if imp.target not in modules:
            continue
        mine, theirs = layer_of(imp.importer), layer_of(imp.target)
        if mine is not None and theirs is not None and theirs > mine:
            where = "in a function" if imp.in_function else "at the top"
            problems.append(f"{_where(imp, modules, root)}: {imp.importer} (layer {LAYERS[mine].name}) imports "
                            f"{imp.target} (layer {LAYERS[theirs].name}, higher) {where} [{RULE_A}]")

    # (b) no circles
    graph: dict[str, dict[str, Import]] = {m: {} for m in modules}
    for imp in imports:
        for ran in _runs(imp, modules):
            if (imp.importer, ran) not in allowed_edges:
                graph[imp.importer].setdefault(ran, imp)
    edges = {(imp.importer, ran) for imp in imports for ran in _runs(imp, modules)}
    problems += [f"allowed circle edge {a} -> {b} is no import any more: delete it" for a, b in
                 sorted(set(allowed_edges) - edges)]
    for circle in _cycles(graph):
        steps = []
        for a, b in itertools.pairwise(circle):
            imp = graph[a][b]
            how = " in a function" if imp.in_function else ""
            via = f" (runs {b}: {a} imports {imp.target})" if imp.target != b else ""
            steps.append(f"{a} -> {b} at {_where(imp, modules, root)}{how}{via}")
        problems.append(f"import circle {' -> '.join(circle)}: {'; '.join(steps)} [{RULE_B}]")

    # (c) in a function: only what is heavy, or what pulls something heavy in at its top
    heavy = _pulls_in_lazy(modules, imports)
    excused = set()
    for imp in imports:
        if imp.in_function and not (is_lazy(imp.target) or imp.target in heavy):
            if (imp.importer, imp.target) in allowed_lazy or imp.importer in lazy_modules:
                excused.update({(imp.importer, imp.target), imp.importer})
                continue
            problems.append(f"{_where(imp, modules, root)}: {imp.importer} imports {imp.target} inside a function "
                            f"[{RULE_C}]")
    problems += [f"allowed function-level import {entry} matches none any more: delete it"
                 for entry in sorted(set(allowed_lazy) | set(lazy_modules), key=str) if entry not in excused]
    return problems


def _pulls_in_lazy(modules, imports: list[Import]) -> set[str]:
    """The modules of ours whose top-level imports (followed through our modules) reach a LAZY module."""
    top: dict[str, set[str]] = {m: set() for m in modules}
    heavy = set()
    for imp in imports:
        if imp.in_function:
            continue
        if is_lazy(imp.target):
            heavy.add(imp.importer)
        top[imp.importer].update(_runs(imp, modules))
    changed = True
    while changed:
        changed = False
        for module, targets in top.items():
            if module not in heavy and targets & heavy:
                heavy.add(module)
                changed = True
    return heavy


def test_the_source_keeps_the_layer_rule_and_has_no_import_circle():
    problems = check(ROOT, ROS_CIRCLES_PENDING, ROS_FUNCTION_IMPORTS_PENDING, FRONT_END_PENDING)
    assert not problems, f"{len(problems)} breaches of the import rule:\n" + "\n".join(problems)


def test_every_module_the_layer_table_names_exists():
    modules = module_table(ROOT)
    missing = [name for layer in LAYERS for name in layer.modules
               if name not in modules and not any(m.startswith(name + ".") for m in modules)]
    assert not missing, f"qsdc_ros/layers.py names modules that do not exist: {', '.join(missing)}"


def test_docs_architecture_shows_the_layer_table():
    """The layers table of docs/architecture.md lists the layers of LAYERS bottom up, each with its modules."""
    text = (ROOT / "docs" / "architecture.md").read_text()
    rows = re.findall(r"^\| (?!layer |---)(.+?) \| (.+?) \| .+ \|$", text, re.M)
    assert [name for name, _ in rows] == [layer.name for layer in LAYERS], rows
    for (name, cell), layer in zip(rows, LAYERS, strict=True):
        assert re.findall(r"`([^`]+)`", cell) == list(layer.modules), name


def long_functions(root: Path, packages=("qsdc_ros", "testbed"), limit: int = MAX_FUNCTION_LINES,
                   allowed=frozenset()) -> list[str]:
    """Every function and method under ``root/<package>`` longer than ``limit`` lines, one line each.

    A function's length is ``end_lineno - lineno + 1``: from its ``def`` (decorators not counted) to its last line,
    docstring and nested functions included. ``allowed``: (file relative to ``root``, qualified name) pairs left
    out; each must still name a function over the limit (else it is reported as stale).
    """
    problems, excused = [], set()
    for package in packages:
        for path in sorted((root / package).rglob("*.py")):
            where = path.relative_to(root).as_posix()

            def visit(node, prefix: str) -> None:
                for child in ast.iter_child_nodes(node):
                    if isinstance(child, (ast.FunctionDef, ast.AsyncFunctionDef, ast.ClassDef)):
                        name = prefix + child.name
                        lines = child.end_lineno - child.lineno + 1
                        if not isinstance(child, ast.ClassDef) and lines > limit:
                            if (where, name) in allowed:
                                excused.add((where, name))
                            else:
                                problems.append(f"{where}:{child.lineno}: {name} is {lines} lines, over {limit}")
                        visit(child, name + ".")
                    else:
                        visit(child, prefix)

            visit(ast.parse(path.read_text(), str(path)), "")
    problems += [f"allowed long function {where} {name} is no longer over {limit} lines: delete it"
                 for where, name in sorted(set(allowed) - excused)]
    return problems


def test_no_function_is_longer_than_80_lines():
    problems = long_functions(ROOT, allowed=LONG_FUNCTIONS_PENDING)
    assert not problems, (f"{len(problems)} functions over {MAX_FUNCTION_LINES} lines (split them into functions "
                          "named for what they do):\n" + "\n".join(problems))


def test_the_size_check_names_each_long_function_with_its_file_and_line(tmp_path):
    def body(indent: int) -> str:  # four lines: with its def, a function of 5
        return "".join(f"{' ' * indent}x = {k}\n" for k in range(4))

    _plant(tmp_path, {
        "qsdc_ros/a.py": f"def short():\n    pass\n\n\nclass C:\n    @staticmethod\n    def long():\n{body(8)}",
        "testbed/b.py": f"async def outer():\n    def inner():\n{body(8)}    return inner\n",
        "other/c.py": f"def elsewhere():\n{body(4)}",
    })
    assert long_functions(tmp_path, limit=4) == [
        "qsdc_ros/a.py:7: C.long is 5 lines, over 4",
        "testbed/b.py:1: outer is 7 lines, over 4",
        "testbed/b.py:2: outer.inner is 5 lines, over 4",
    ]
    assert long_functions(tmp_path, limit=4, allowed={("testbed/b.py", "outer"), ("qsdc_ros/a.py", "short")}) == [
        "qsdc_ros/a.py:7: C.long is 5 lines, over 4",
        "testbed/b.py:2: outer.inner is 5 lines, over 4",
        "allowed long function qsdc_ros/a.py short is no longer over 4 lines: delete it",
    ]


def _plant(root: Path, files: dict[str, str]) -> None:
    for name, text in files.items():
        path = root / name
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(text)


def test_the_checker_finds_planted_breaches_of_each_rule(tmp_path):
    _plant(tmp_path, {
        "qsdc_ros/__init__.py": "",
        "qsdc_ros/quantum/__init__.py": "",
        # (a) quantum reaches up to the engine
        "qsdc_ros/quantum/states.py": "from ..engine.run import go\n",
        "qsdc_ros/engine/__init__.py": "",
        "qsdc_ros/engine/run.py": "def go():\n    pass\n",
        # (b) a circle inside one layer, one side hidden in a function
        "qsdc_ros/control/__init__.py": "",
        "qsdc_ros/control/a.py": "from . import b\n",
        "qsdc_ros/control/b.py": "def f():\n    from .a import x\n",
        # (c) numpy in a function is no heavy dependency; matplotlib is, and so is a plots module
        "qsdc_ros/plots/__init__.py": "",
        "qsdc_ros/plots/draw.py": "import matplotlib.pyplot as plt\n",
        "qsdc_ros/engine/show.py": ("def show():\n    import numpy as np\n    import matplotlib\n"
                                    "    from ..plots.draw import plt\n"),
        # in no layer
        "qsdc_ros/stray.py": "",
    })
    problems = check(tmp_path)
    assert problems == [
        "qsdc_ros/stray.py: qsdc_ros.stray is in no layer of qsdc_ros/layers.py",
        f"qsdc_ros/quantum/states.py:1: qsdc_ros.quantum.states (layer quantum) imports qsdc_ros.engine.run "
        f"(layer engine, higher) at the top [{RULE_A}]",
        f"import circle qsdc_ros.control.a -> qsdc_ros.control.b -> qsdc_ros.control.a: qsdc_ros.control.a -> "
        f"qsdc_ros.control.b at qsdc_ros/control/a.py:1; qsdc_ros.control.b -> qsdc_ros.control.a at "
        f"qsdc_ros/control/b.py:2 in a function [{RULE_B}]",
        f"qsdc_ros/control/b.py:2: qsdc_ros.control.b imports qsdc_ros.control.a inside a function [{RULE_C}]",
        f"qsdc_ros/engine/show.py:2: qsdc_ros.engine.show imports numpy inside a function [{RULE_C}]",
    ], "\n".join(problems)
    # the allow-lists take out exactly what they name, and say when an entry matches nothing
    circle_edge, lazy_import = ("qsdc_ros.control.b", "qsdc_ros.control.a"), ("qsdc_ros.engine.show", "numpy")
    assert check(tmp_path, {circle_edge}, {circle_edge, lazy_import}) == problems[:2]
    assert check(tmp_path, {circle_edge}, {circle_edge}, {"qsdc_ros.engine.show", "qsdc_ros.plots"}) == [
        *problems[:2], "allowed function-level import qsdc_ros.plots matches none any more: delete it"]
    assert check(tmp_path, {("qsdc_ros.control.a", "qsdc_ros.plots")}) == [
        *problems[:2], "allowed circle edge qsdc_ros.control.a -> qsdc_ros.plots is no import any more: delete it",
        *problems[2:]]


def test_a_circle_through_a_package_init_counts(tmp_path):
    """Importing a submodule runs its package's ``__init__`` first: a circle through one is a circle."""
    _plant(tmp_path, {
        "qsdc_ros/__init__.py": "",
        "qsdc_ros/schema/__init__.py": "from ..grid.plant import Plant\n",
        "qsdc_ros/schema/events.py": "",
        "qsdc_ros/grid/__init__.py": "",
        "qsdc_ros/grid/plant.py": "from ..schema.events import Event\n",
    })
    problems = check(tmp_path)
    assert any(p.startswith("import circle qsdc_ros.grid.plant -> qsdc_ros.schema -> qsdc_ros.grid.plant: ")
               and "(runs qsdc_ros.schema: qsdc_ros.grid.plant imports qsdc_ros.schema.events)" in p
               for p in problems), "\n".join(problems)
    assert any("(a)" in p and "qsdc_ros/schema/__init__.py:1" in p for p in problems), "\n".join(problems)

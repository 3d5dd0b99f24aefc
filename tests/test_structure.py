"""The package's shape: no import cycle, the analysis free of training code, a command line
that does not know the algorithms."""

import ast
import subprocess
import sys
from pathlib import Path

PACKAGE = Path(__file__).resolve().parent.parent / "evorobotpy2"


def module_name(path):
    rel = path.relative_to(PACKAGE.parent).with_suffix("")
    parts = list(rel.parts)
    if parts[-1] == "__init__":
        parts.pop()
    return ".".join(parts)


def top_level_imports(path):
    """Package modules imported when ``path`` is imported (not those imported in functions)."""
    name = module_name(path)
    package = name if path.name == "__init__.py" else name.rpartition(".")[0]
    found = set()
    for node in ast.parse(path.read_text()).body:
        if isinstance(node, ast.ImportFrom):
            if node.level:
                base = package.split(".")
                base = base[: len(base) - node.level + 1]
                target = ".".join(base + ([node.module] if node.module else []))
            else:
                target = node.module or ""
            if target.startswith("evorobotpy2"):
                found.add(target)
                for alias in node.names:
                    found.add(f"{target}.{alias.name}")
        elif isinstance(node, ast.Import):
            found.update(a.name for a in node.names if a.name.startswith("evorobotpy2"))
    return found


def cycles_of(imports):
    """The import cycles among the package's modules, with ``imports(path)`` the modules a
    file imports."""
    modules = {module_name(p): p for p in PACKAGE.rglob("*.py")}
    graph = {m: {t for t in imports(p) if t in modules and t != m} for m, p in modules.items()}
    visiting, done, cycles = set(), set(), []

    def visit(m, path):
        if m in done:
            return
        if m in visiting:
            cycles.append(path[path.index(m) :] + [m])
            return
        visiting.add(m)
        for t in sorted(graph[m]):
            visit(t, path + [t])
        visiting.discard(m)
        done.add(m)

    for m in sorted(graph):
        visit(m, [m])
    return cycles


def test_the_package_has_no_import_cycle():
    assert not cycles_of(top_level_imports)


def test_no_import_inside_a_function_or_for_type_checking_closes_a_cycle():
    """A function-level import hides a cycle from the interpreter, not from the design."""
    assert not cycles_of(all_imports)


def all_imports(path):
    """Every module ``path`` imports, at the top or inside functions, as absolute names."""
    name = module_name(path)
    package = name if path.name == "__init__.py" else name.rpartition(".")[0]
    found = set()
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.ImportFrom):
            base = (
                package.split(".")[: len(package.split(".")) - node.level + 1] if node.level else []
            )
            target = ".".join(base + ([node.module] if node.module else []))
            if node.module:  # "from . import x" imports the module x, not the package's face
                found.add(target)
            found.update(f"{target}.{alias.name}" for alias in node.names)
        elif isinstance(node, ast.Import):
            found.update(a.name for a in node.names)
    return found


def implementation_modules():
    """The modules that train (the registry's implementations, the optimiser, the network,
    MPI), whatever they are called."""
    from evorobotpy2.algorithms import ALGORITHMS

    modules = {spec.implementation_path.split(":")[0] for spec in ALGORITHMS.values()}
    return modules | {"evorobotpy2.algorithms.openaies", "evorobotpy2.net", "evorobotpy2.mpi"}


def test_the_analysis_loads_no_optimiser_training_loop_or_cython_module():
    code = (
        "import sys, evorobotpy2.analysis, evorobotpy2.experiments, evorobotpy2.schedulers\n"
        "print(sorted(m for m in sys.modules if m.startswith('evorobotpy2')))\n"
        "print(sorted(m for m in ('torch', 'stable_baselines3', 'mpi4py') if m in sys.modules))\n"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    loaded, heavy = (ast.literal_eval(line) for line in out.stdout.splitlines())
    assert "evorobotpy2.analysis" in loaded  # the check sees what was imported
    assert not set(loaded) & implementation_modules(), sorted(
        set(loaded) & implementation_modules()
    )
    assert heavy == []


def test_the_command_line_imports_no_algorithm_and_compares_no_algorithm_name():
    from evorobotpy2.algorithms import ALGORITHMS

    for cli in ("cli.py", "cli_analysis.py"):
        imported = all_imports(PACKAGE / cli)
        assert not imported & implementation_modules(), (cli, imported & implementation_modules())
    names = {n.lower() for s in ALGORITHMS.values() for n in (s.name, *s.aliases)}
    tree = ast.parse((PACKAGE / "cli.py").read_text())
    for node in ast.walk(tree):
        if isinstance(node, ast.Compare):
            for side in [node.left, *node.comparators]:
                for c in ast.walk(side):
                    if isinstance(c, ast.Constant) and isinstance(c.value, str):
                        assert c.value.lower() not in names, ast.unparse(node)

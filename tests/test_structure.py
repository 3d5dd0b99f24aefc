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


def test_the_package_has_no_import_cycle():
    modules = {module_name(p): p for p in PACKAGE.rglob("*.py")}
    graph = {
        m: {t for t in top_level_imports(p) if t in modules and t != m} for m, p in modules.items()
    }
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
    assert not cycles, cycles


def test_the_analysis_imports_no_training_code_and_no_network():
    code = (
        "import sys, evorobotpy2.analysis, evorobotpy2.experiments\n"
        "heavy = ['evorobotpy2.net', 'evorobotpy2.evolution', 'evorobotpy2.rl', "
        "'evorobotpy2.mpi', 'evorobotpy2.algorithms.openaies.OpenAIES', 'torch', "
        "'stable_baselines3', 'mpi4py']\n"
        "print([m for m in heavy if m in sys.modules])\n"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "[]"


def test_the_command_line_does_not_branch_on_the_algorithm():
    source = (PACKAGE / "cli.py").read_text()
    for word in ("PPO", "TD3", "SAC", "OpenAI-ES", "family", "rl.", "evolution", "mpi"):
        assert word not in source, word

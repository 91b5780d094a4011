"""The house's rules, checked on the code: one-way layering, no cycles, no function-local gearlib imports.

The layers and the acyclic-siblings contract are import-linter's (``[tool.importlinter]`` in
pyproject.toml); a deliberate upward import in a copy of the package shows that the check can fail.
"""

import ast
import os
import shutil
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
PACKAGE = ROOT / "gearlib"
# the command line's lazy subcommands: `gearlib --help` must not pay for numba, scipy or gmsh
LAZY_IMPORTS_ALLOWED = {PACKAGE / "cli.py"}


def _lint_imports(cwd: Path) -> subprocess.CompletedProcess:
    env = {**os.environ, "PYTHONPATH": str(cwd)}
    return subprocess.run([sys.executable, "-c", "import sys; from importlinter.cli import lint_imports_command; "
                           "sys.exit(lint_imports_command())"], cwd=cwd, env=env, capture_output=True, text=True)


def test_the_layering_contracts_hold():
    run = _lint_imports(ROOT)
    assert run.returncode == 0, run.stdout + run.stderr
    assert "2 kept, 0 broken" in run.stdout


def test_an_upward_import_breaks_the_layering(tmp_path):
    shutil.copytree(PACKAGE, tmp_path / "gearlib", ignore=shutil.ignore_patterns("__pycache__"))
    shutil.copy(ROOT / "pyproject.toml", tmp_path)
    io = tmp_path / "gearlib" / "core" / "io.py"
    io.write_text(io.read_text() + "\nimport gearlib.ml.stage  # noqa: E402  (deliberately upward)\n")
    run = _lint_imports(tmp_path)
    assert run.returncode != 0
    assert "gearlib.core.io -> gearlib.ml.stage" in run.stdout


def _local_gearlib_imports(path: Path) -> list[str]:
    tree = ast.parse(path.read_text(), str(path))
    found = []
    for node in ast.walk(tree):
        if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)):
            for inner in ast.walk(node):
                if isinstance(inner, ast.ImportFrom) and (inner.module or "").startswith("gearlib"):
                    found.append(f"{path.relative_to(ROOT)}:{inner.lineno} from {inner.module}")
                elif isinstance(inner, ast.Import) and any(a.name.startswith("gearlib") for a in inner.names):
                    found.append(f"{path.relative_to(ROOT)}:{inner.lineno} import {inner.names[0].name}")
    return found


def test_gearlib_imports_sit_at_the_top_of_their_modules():
    found = [hit for path in sorted(PACKAGE.rglob("*.py")) if path not in LAZY_IMPORTS_ALLOWED
             for hit in _local_gearlib_imports(path)]
    assert found == []


def test_no_module_is_over_500_lines():
    long = {str(p.relative_to(ROOT)): n for p in PACKAGE.rglob("*.py") if (n := len(p.read_text().splitlines())) > 500}
    assert long == {}

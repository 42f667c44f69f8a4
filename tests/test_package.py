"""The Python side is one package, `evorobotpy`, reached by import: no module edits the
import path, its modules import each other without cycles (lazy imports included), the
scripts of bin/ are thin, and `python -m evorobotpy` is bin/es.py."""
import ast
import os
import subprocess
import sys
from pathlib import Path

import evorobotpy
from conftest import ROOT, run_es, write_ini

PACKAGE = os.path.dirname(evorobotpy.__file__)
PATH_EDITS = ("sys.path.insert", "sys.path.append", "sys.path[", "sys.path +=", "PYTHONPATH")


def tracked_files(*patterns):
    out = subprocess.run(["git", "ls-files", *patterns], cwd=ROOT, capture_output=True, text=True)
    return [os.path.join(ROOT, p) for p in out.stdout.split()]


def test_nothing_edits_the_import_path():
    files = tracked_files("*.py", "*.md", "*.ini", "Makefile", ".ci/run")
    if not files:
        files = [os.path.join(d, f) for d, _, names in os.walk(ROOT) if "venv" not in d
                 for f in names if f.endswith((".py", ".md"))]
    me = os.path.abspath(__file__)
    offenders = [(os.path.relpath(path, ROOT), edit) for path in files if path != me
                 for edit in PATH_EDITS if edit in Path(path).read_text(encoding="utf-8")]
    assert offenders == []


def package_imports(path):
    """The evorobotpy modules that the module at `path` imports, wherever the import is
    (but under `if TYPE_CHECKING:`, which only the type checker reads)."""
    tree = ast.parse(Path(path).read_text())
    for node in ast.walk(tree):
        if isinstance(node, ast.If) and ast.unparse(node.test) == "TYPE_CHECKING":
            node.body = []
    found = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            found |= {a.name for a in node.names if a.name.startswith("evorobotpy.")}
        elif isinstance(node, ast.ImportFrom) and node.module and node.module.startswith("evorobotpy"):
            if node.module == "evorobotpy":      # from evorobotpy import config, files
                found |= {f"evorobotpy.{a.name}" for a in node.names}
            else:
                found.add(node.module)
    return found


def test_the_package_has_no_import_cycles():
    modules = {f"evorobotpy.{name[:-3]}": os.path.join(PACKAGE, name)
               for name in os.listdir(PACKAGE) if name.endswith(".py") and name != "__init__.py"}
    graph = {name: package_imports(path) & set(modules) for name, path in modules.items()}
    done, active = set(), []

    def visit(name):
        assert name not in active, "import cycle: " + " -> ".join(active[active.index(name):] + [name])
        if name in done:
            return
        active.append(name)
        for other in sorted(graph[name]):
            visit(other)
        active.pop()
        done.add(name)

    for name in sorted(graph):
        visit(name)


def test_scripts_in_bin_are_thin():
    for path in tracked_files("bin/*.py") or []:
        code = [line for line in Path(path).read_text().splitlines() if line.strip() and not line.startswith("#")]
        assert len(code) <= 8, f"{path} has {len(code)} lines"
        assert "from evorobotpy." in "".join(code)


def test_importing_the_package_loads_no_numpy():
    # the command line sets its BLAS thread limits before numpy is first imported
    code = "import sys, evorobotpy, evorobotpy.cli; print('numpy' in sys.modules)"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "False"


def test_the_optimizer_interface_is_a_leaf():
    """Writing an optimizer loads its plain types only: no network, environment or workers."""
    code = ("import sys, evorobotpy.optimizer; print(sorted(m for m in sys.modules if m.startswith("
            "'evorobotpy'))); print('net' in sys.modules, 'multiprocessing' in sys.modules)")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.splitlines() == [
        "['evorobotpy', 'evorobotpy.interface', 'evorobotpy.optimizer', 'evorobotpy.options', 'evorobotpy.seeding']",
        "False False"]


def test_modules_are_loaded_by_name_only_where_the_user_names_them():
    """Edges in the open: the package reaches its modules, the compiled tasks and the
    Gymnasium providers by import statements (envnames.py is their registry); a module is
    imported by its name only when a user gives the name (module:Class, [ADAPT] import)."""
    by_name = {}
    for name in sorted(os.listdir(PACKAGE)):
        if name.endswith(".py"):
            for node in ast.walk(ast.parse(Path(os.path.join(PACKAGE, name)).read_text())):
                if isinstance(node, ast.Call) and ast.unparse(node.func) in (
                        "importlib.import_module", "__import__", "importlib.util.spec_from_file_location"):
                    by_name.setdefault(name, []).append(ast.unparse(node.args[0]))
    assert by_name == {"algorithms.py": ["module_name", "module_name"], "envnames.py": ["module"]}
    from evorobotpy import envnames
    assert set(envnames.ER_TASKS) == {"ErDiscrim", "ErDpole", "ErPredprey"}
    assert [task.load().__name__ for task in envnames.ER_TASKS.values()] == list(envnames.ER_TASKS)


def test_python_m_evorobotpy_is_es_py(workdir):
    write_ini(workdir, "[ADAPT]\nenvironment = CartPole-v1\nmaxmsteps = 0.003\nsampleSize = 4\n"
                       "[POLICY]\nntrials = 1\nnttrials = 2\nmaxsteps = 100\nnhiddens = 3\n")
    script = run_es(["-f", "test.ini", "-s", "2", "-w", "1"], workdir)
    stat = Path(os.path.join(workdir, "statS2.npy")).read_bytes()
    os.remove(os.path.join(workdir, "checkpointS2.npz"))
    module = subprocess.run([sys.executable, "-m", "evorobotpy", "-f", "test.ini", "-s", "2", "-w", "1"],
                            cwd=workdir, capture_output=True, text=True, timeout=300)
    assert script.returncode == module.returncode == 0, script.stderr + module.stderr
    strip = [line for line in script.stdout.splitlines() if not line.startswith("Simulation time")]
    assert strip == [line for line in module.stdout.splitlines() if not line.startswith("Simulation time")]
    assert Path(os.path.join(workdir, "statS2.npy")).read_bytes() == stat
    script = os.path.join(ROOT, "bin", "es.py")
    helps = [subprocess.run(command, cwd=workdir, capture_output=True, text=True).stdout for command in
             ([sys.executable, script], [sys.executable, "-m", "evorobotpy"])]
    # the same help, each naming the command as it was typed
    assert f"python3 {script} -f acrobot.ini -s 11" in helps[0] and "-f FILE" in helps[0]
    assert "    python -m evorobotpy -f acrobot.ini -s 11" in helps[1]
    assert helps[0].replace(f"python3 {script}", "CMD").split() == \
        helps[1].replace("python -m evorobotpy", "CMD").split()
    bad = subprocess.run([sys.executable, "-m", "evorobotpy", "-f", "missing.ini"], cwd=workdir,
                         capture_output=True, text=True)
    assert bad.returncode == 2
    assert bad.stderr == "python -m evorobotpy: error: the .ini file missing.ini does not exist\n"


def unannotated(path):
    """The public functions and methods of the module at `path` (and the constructors of its
    public classes) that leave a parameter or their result without a type."""
    missing = []

    def check(function, where):
        a = function.args
        params = [p for p in (*a.posonlyargs, *a.args, *a.kwonlyargs, a.vararg, a.kwarg)
                  if p is not None and p.arg not in ("self", "cls")]
        if any(p.annotation is None for p in params) or (function.returns is None and function.name != "__init__"):
            missing.append(where + function.name)

    for node in ast.parse(Path(path).read_text()).body:
        if isinstance(node, ast.FunctionDef) and not node.name.startswith("_"):
            check(node, "")
        elif isinstance(node, ast.ClassDef) and not node.name.startswith("_"):
            for item in node.body:
                if isinstance(item, ast.FunctionDef) and (not item.name.startswith("_") or item.name == "__init__"):
                    check(item, node.name + ".")
    return missing


def test_every_public_function_is_annotated():
    """Every public function and method says what it takes and returns (closures inside
    functions, callbacks, are not API)."""
    missing = {name: unannotated(os.path.join(PACKAGE, name)) for name in sorted(os.listdir(PACKAGE))
               if name.endswith(".py")}
    assert {name: functions for name, functions in missing.items() if functions} == {}

"""The Python side is one package, `evorobotpy`, reached by import: no module edits the
import path, its modules import each other without cycles (lazy imports included), the
scripts of bin/ are thin, and `python -m evorobotpy` is bin/es.py."""
import ast
import os
import subprocess
import sys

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
                 for edit in PATH_EDITS if edit in open(path, encoding="utf-8").read()]
    assert offenders == []


def package_imports(path):
    """The evorobotpy modules that the module at `path` imports, wherever the import is."""
    found = set()
    for node in ast.walk(ast.parse(open(path).read())):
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
        code = [line for line in open(path) if line.strip() and not line.startswith("#")]
        assert len(code) <= 8, f"{path} has {len(code)} lines"
        assert "from evorobotpy." in "".join(code)


def test_importing_the_package_loads_no_numpy():
    # the command line sets its BLAS thread limits before numpy is first imported
    code = "import sys, evorobotpy, evorobotpy.cli; print('numpy' in sys.modules)"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "False"


def test_python_m_evorobotpy_is_es_py(workdir):
    write_ini(workdir, "[ADAPT]\nenvironment = CartPole-v1\nmaxmsteps = 0.003\nsampleSize = 4\n"
                       "[POLICY]\nntrials = 1\nnttrials = 2\nmaxsteps = 100\nnhiddens = 3\n")
    script = run_es(["-f", "test.ini", "-s", "2", "-w", "1"], workdir)
    stat = open(os.path.join(workdir, "statS2.npy"), "rb").read()
    os.remove(os.path.join(workdir, "checkpointS2.npz"))
    module = subprocess.run([sys.executable, "-m", "evorobotpy", "-f", "test.ini", "-s", "2", "-w", "1"],
                            cwd=workdir, capture_output=True, text=True, timeout=300)
    assert script.returncode == module.returncode == 0, script.stderr + module.stderr
    strip = [line for line in script.stdout.splitlines() if not line.startswith("Simulation time")]
    assert strip == [line for line in module.stdout.splitlines() if not line.startswith("Simulation time")]
    assert open(os.path.join(workdir, "statS2.npy"), "rb").read() == stat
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


TYPED_MODULES = ("api", "config", "optimizer", "runner", "algorithms", "evaluation", "evaluators",
                 "files", "seeding", "errors", "envnames", "runs", "openai_es", "salimans", "sss",
                 "cmaes", "policy", "replay", "cli", "invocation")


def test_the_public_api_has_type_hints():
    """Every public function and method of the modules a researcher imports says what it
    returns and takes (evaluators, policies and configs are duck-typed: a comment may
    say it instead of an annotation)."""
    missing = []
    for name in TYPED_MODULES:
        path = os.path.join(PACKAGE, name + ".py")
        lines = open(path).read().splitlines()
        for node in ast.walk(ast.parse("\n".join(lines))):
            if isinstance(node, ast.FunctionDef) and not node.name.startswith("_"):
                commented = "# ->" in lines[node.lineno - 1] or "# ->" in lines[node.body[0].lineno - 2]
                if node.returns is None and not commented:
                    missing.append(f"{name}.{node.name}")
    # closures inside functions (callbacks) are not API
    assert [m for m in missing if m.split(".")[1] not in ("report", "watcher", "append", "fill")] == []

"""`import leaven` without its compiled module, with a broken one, or without
ParaView's VTK: an ImportError that says what is missing, where it looked and
what Python it needs (not "partially initialized module ... circular import").

The package's Python files are copied from the build tree (found on
PYTHONPATH) into a temporary folder, without LeavenFilters*.so or with a
broken one, and imported there by a child process of this Python.
"""

import glob
import importlib.util
import os
import shutil
import subprocess
import sys
import tempfile

from LeavenTestChecks import check, exit_on_failures  # noqa: E402


def import_in_child(pythonpath, code="import leaven"):
    env = dict(os.environ, PYTHONPATH=pythonpath)
    child = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True, timeout=120)
    return child.returncode, child.stderr


spec = importlib.util.find_spec("leaven")  # finds the package without importing it
check(spec is not None and spec.submodule_search_locations, "the built leaven package is on PYTHONPATH")
exit_on_failures()
built = list(spec.submodule_search_locations)[0]
check(glob.glob(os.path.join(built, "LeavenFilters*.so")), "the build has LeavenFilters*.so in %s" % built)

with tempfile.TemporaryDirectory() as root:
    package = os.path.join(root, "leaven")
    os.mkdir(package)
    for source in glob.glob(os.path.join(built, "*.py")):
        shutil.copy(source, package)

    # 1. No compiled module.
    code, stderr = import_in_child(root)
    last = stderr.strip().splitlines()[-1] if stderr.strip() else ""
    check(code != 0, "import without LeavenFilters fails")
    check(last.startswith("ModuleNotFoundError: the compiled module LeavenFilters was not found in %s" % package),
          "says the compiled module is missing and where it looked: %r" % last)
    check("pvpython" in last and "/usr/bin/python3" in last and "python3-paraview" in last,
          "says which Python it needs: %r" % last)
    check("circular import" not in stderr, "no talk of a circular import: %r" % stderr)

    # 2. A file of that name that is no shared library.
    with open(os.path.join(package, os.path.basename(glob.glob(os.path.join(built, "LeavenFilters*.so"))[0])),
              "w") as broken:
        broken.write("not a shared library\n")
    code, stderr = import_in_child(root)
    last = stderr.strip().splitlines()[-1] if stderr.strip() else ""
    check(code != 0 and last.startswith("ImportError: the compiled module LeavenFilters in %s could not be loaded"
                                        % package), "a broken module says it could not be loaded: %r" % last)

# 3. The real package, in a Python that cannot import vtkmodules.
code, stderr = import_in_child(os.environ.get("PYTHONPATH", ""),
                               "import sys; sys.modules['vtkmodules'] = None; import leaven")
last = stderr.strip().splitlines()[-1] if stderr.strip() else ""
check(code != 0 and last.startswith("ImportError: Leaven needs the VTK that ParaView 5.11 ships")
      and "cannot import vtkmodules" in last and sys.executable in last,
      "without vtkmodules: says ParaView's VTK is needed and which Python was used: %r" % last)

# 4. And the real package imports.
code, stderr = import_in_child(os.environ.get("PYTHONPATH", ""), "import leaven; leaven.sample_surface")
check(code == 0, "the built package imports: %r" % stderr)

exit_on_failures()
print("import error test passed")

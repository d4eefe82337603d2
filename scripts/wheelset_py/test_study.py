"""The main job at reduced length (ctest: study_quick_artefacts): the quick study runs into a temporary folder and
the check of that folder (wheelset_py.check) finds every artefact and the report's numbers equal to the JSON
outputs. Needs the tool: WHEELSET_EXE=path/to/wheelset (skipped when unset)."""
import os
import subprocess
import sys

import pytest

from wheelset_py import check

SCRIPTS = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


@pytest.fixture(scope="module")
def exe():
    path = os.environ.get("WHEELSET_EXE")
    if not path:
        pytest.skip("WHEELSET_EXE is not set: set it to the wheelset tool (e.g. build/release/apps/wheelset/wheelset) "
                    "to run the quick study")
    assert os.path.isfile(path) and os.access(path, os.X_OK), f"WHEELSET_EXE={path} is not an executable file"
    return os.path.abspath(path)


def test_quick_study_passes_the_check(exe, tmp_path):
    out = tmp_path / "study_quick"
    env = dict(os.environ, PYTHONPATH=os.pathsep.join(filter(None, [SCRIPTS, os.environ.get("PYTHONPATH")])))
    p = subprocess.run([sys.executable, "-m", "wheelset_py.study", "--quick", "--out", str(out), "--exe", exe],
                       env=env, capture_output=True, text=True, timeout=280)
    assert p.returncode == 0, f"the quick study failed (exit {p.returncode}):\n{p.stderr}"
    errors, n = check.problems(str(out))
    assert n > 0
    assert not errors, "the check of the quick study found problems:\n" + "\n".join(errors)

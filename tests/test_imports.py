"""What importing costs: `import t2a` and a backend lookup load no robot solver, and
subpackages and public names load on first use."""

from __future__ import annotations

import importlib
import subprocess
import sys
import textwrap
from pathlib import Path

import pytest

import t2a
from robot_plans import block_plan

SRC = Path(__file__).resolve().parents[1] / "src"
HEAVY = ("pinocchio", "coal", "ruckig", "pybullet")
LAZY_PACKAGES = ("t2a.assembly", "t2a.generators", "t2a.render", "t2a.providers", "t2a.pipeline")


def _fresh(code: str) -> str:
    """Run ``code`` in a new interpreter on this checkout; its stdout."""
    done = subprocess.run(
        [sys.executable, "-c", textwrap.dedent(code)],
        capture_output=True,
        text=True,
        timeout=120,
        env={"PYTHONPATH": str(SRC), "PATH": "/usr/bin:/bin"},
    )
    assert done.returncode == 0, done.stderr
    return done.stdout.strip()


def test_a_lookup_and_a_feasibility_report_load_no_robot_solver(tmp_path):
    report = tmp_path / "feasibility.json"
    report.write_text(t2a.check_plan(block_plan(2, 1, 1, top_panels=False)).model_dump_json())
    loaded = _fresh(f"""
        import sys
        import t2a
        t2a.get_generator("parametric")
        t2a.robot.report.FeasibilityReport.model_validate_json(open({str(report)!r}).read())
        print(",".join(m for m in {HEAVY!r} if m in sys.modules))
    """)
    assert loaded == ""


def test_subpackages_are_attributes_that_load_on_first_use():
    out = _fresh("""
        import sys
        import t2a
        print("t2a.robot" in sys.modules, "robot" in dir(t2a))
        print(t2a.robot.UR20.__name__, "t2a.robot" in sys.modules)
        print(t2a.evaluation.__name__, t2a.pipeline.STAGES[0])
    """)
    assert out.splitlines() == ["False True", "UR20 True", "t2a.evaluation generate"]
    with pytest.raises(AttributeError, match="no attribute 'nonesuch'"):
        t2a.nonesuch  # noqa: B018


def test_package_names_load_their_module_on_first_use():
    out = _fresh("""
        import sys
        import t2a.render
        print("t2a.render.api" in sys.modules)
        t2a.render.render_mesh
        print("t2a.render.api" in sys.modules)
    """)
    assert out.splitlines() == ["False", "True"]


@pytest.mark.parametrize("name", LAZY_PACKAGES)
def test_every_listed_name_resolves_and_is_in_dir(name):
    package = importlib.import_module(name)
    for public in package.__all__:
        assert getattr(package, public) is not None
        assert public in dir(package)
    with pytest.raises(AttributeError, match=f"module '{name}' has no attribute 'nonesuch'"):
        package.nonesuch  # noqa: B018


def test_a_function_named_as_its_module_stays_the_function():
    import t2a.discretize
    import t2a.discretize.normalize  # importing the module must not replace the function

    assert callable(t2a.discretize.normalize) and t2a.discretize.normalize is t2a.normalize
    assert t2a.discretize.voxelize is t2a.voxelize

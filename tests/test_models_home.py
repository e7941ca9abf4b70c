"""The typed values live in `t2a.models`; the older import paths keep working."""

from __future__ import annotations

import pytest

import t2a.models


def test_the_report_models_live_in_models_and_keep_their_old_paths():
    from t2a.assembly.stability import StabilityReport
    from t2a.executors.report import ExecutionReport
    from t2a.reason.context import Images
    from t2a.robot.motion import MotionLimits
    from t2a.robot.report import FeasibilityReport, MotionStepCheck

    assert StabilityReport is t2a.models.StabilityReport
    assert FeasibilityReport is t2a.models.FeasibilityReport
    assert MotionStepCheck is t2a.models.MotionStepCheck
    assert MotionLimits is t2a.models.MotionLimits
    assert ExecutionReport is t2a.models.ExecutionReport
    assert Images is t2a.models.Images
    assert issubclass(FeasibilityReport, t2a.models.T2AModel)


@pytest.mark.parametrize(
    ("module", "new"),
    [("t2a.assembly.stability", "BuildStateCheck"), ("t2a.robot.report", "MotionStepCheck")],
)
def test_step_check_is_a_deprecated_alias(module, new):
    import importlib

    mod = importlib.import_module(module)
    with pytest.warns(DeprecationWarning, match=new):
        old = mod.StepCheck
    assert old is getattr(t2a.models, new)


def test_the_html_report_module_keeps_its_old_name():
    import t2a.pipeline.html_report
    import t2a.pipeline.report

    assert t2a.pipeline.report is t2a.pipeline.html_report

"""The assembly plan: components, a supported build order, its checks and its exports.

- `plan_assembly` / `replan_panels` (`t2a.assembly.sequence`): cubes and panels
  with poses, in a bottom-to-top, supported, connected order.
- `verify_sequence` (`t2a.assembly.verify`): what is wrong with an order.
- `check_stability` (`t2a.assembly.stability`): a static linear program over
  contact and magnet forces (scipy HiGHS).
- `edit_plan` / `disassembly_plan` (`t2a.assembly.edit`): change a built
  structure, or take it back into stock, in a supported, stable order.
- `bill_of_materials` (`t2a.assembly.bom`) and the files of `t2a.assembly.export`.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from t2a._lazy import lazy_exports

if TYPE_CHECKING:
    from t2a.assembly.bom import BillOfMaterials, bill_of_materials
    from t2a.assembly.edit import disassembly_plan, edit_plan
    from t2a.assembly.export import (
        assembly_scene,
        components_csv,
        export_plan,
        load_plan,
        plan_json,
        render_assembly,
        save_assembly_glb,
        save_components_csv,
        save_plan,
    )
    from t2a.assembly.sequence import plan_assembly, replan_panels
    from t2a.assembly.stability import (
        BuildStateCheck,
        ConnectionLoad,
        Overhang,
        StabilityReport,
        check_stability,
    )
    from t2a.assembly.verify import Violation, verify_sequence

__all__ = [
    "BillOfMaterials",
    "BuildStateCheck",
    "ConnectionLoad",
    "Overhang",
    "StabilityReport",
    "Violation",
    "assembly_scene",
    "bill_of_materials",
    "check_stability",
    "components_csv",
    "disassembly_plan",
    "edit_plan",
    "export_plan",
    "load_plan",
    "plan_assembly",
    "plan_json",
    "render_assembly",
    "replan_panels",
    "save_assembly_glb",
    "save_components_csv",
    "save_plan",
    "verify_sequence",
]

__getattr__, __dir__ = lazy_exports(
    __name__,
    {
        "BillOfMaterials": "t2a.assembly.bom",
        "BuildStateCheck": "t2a.assembly.stability",
        "ConnectionLoad": "t2a.assembly.stability",
        "Overhang": "t2a.assembly.stability",
        "StabilityReport": "t2a.assembly.stability",
        "StepCheck": "t2a.assembly.stability",  # deprecated: BuildStateCheck
        "Violation": "t2a.assembly.verify",
        "assembly_scene": "t2a.assembly.export",
        "bill_of_materials": "t2a.assembly.bom",
        "check_stability": "t2a.assembly.stability",
        "components_csv": "t2a.assembly.export",
        "disassembly_plan": "t2a.assembly.edit",
        "edit_plan": "t2a.assembly.edit",
        "export_plan": "t2a.assembly.export",
        "load_plan": "t2a.assembly.export",
        "plan_assembly": "t2a.assembly.sequence",
        "plan_json": "t2a.assembly.export",
        "render_assembly": "t2a.assembly.export",
        "replan_panels": "t2a.assembly.sequence",
        "save_assembly_glb": "t2a.assembly.export",
        "save_components_csv": "t2a.assembly.export",
        "save_plan": "t2a.assembly.export",
        "verify_sequence": "t2a.assembly.verify",
    },
)

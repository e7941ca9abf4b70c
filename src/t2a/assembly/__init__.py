"""The assembly plan: components, a supported build order, its checks and its exports.

- `plan_assembly` / `replan_panels` (`t2a.assembly.sequence`): cubes and panels
  with poses, in a bottom-to-top, supported, connected order.
- `verify_sequence` (`t2a.assembly.verify`): what is wrong with an order.
- `check_stability` (`t2a.assembly.stability`): a static linear program over
  contact and magnet forces (scipy HiGHS).
- `bill_of_materials` (`t2a.assembly.bom`) and the files of `t2a.assembly.export`.
"""

from t2a.assembly.sequence import plan_assembly, replan_panels
from t2a.assembly.verify import Violation, verify_sequence

__all__ = [
    "Violation",
    "plan_assembly",
    "replan_panels",
    "verify_sequence",
]

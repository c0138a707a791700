"""Probe (run with Debian's python): the shear stiffness of a saved deposit's contacts before and
after the wall run's restore (workflow/yade/_scene.restore_shear_stiffness).

    /usr/bin/python3 tests/dem/shear_stiffness_probe.py DEPOSIT_DIR

Prints one JSON line: the distinct ks of the real contacts as saved and as restored, the number
restored, and the materials' ks after the restore.
"""

import json
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "workflow" / "yade"))

import _scene  # noqa: E402

deposit = Path(sys.argv[1])
_scene.import_yade()
O = _scene.O
O.load(str(deposit / "state.yade.gz"))
spec = json.loads((deposit / "sample.json").read_text())["spec"]


def distinct_ks():
    return sorted({inter.phys.ks for inter in O.interactions if inter.isReal})


saved = distinct_ks()
pmat, wmat = _scene.material_ids()
restored = _scene.restore_shear_stiffness(pmat, wmat, spec)
print(
    json.dumps(
        {
            "saved": saved,
            "restored": distinct_ks(),
            "restored_contacts": restored,
            "real_contacts": O.interactions.countReal(),
            "materials_ks": [O.materials[pmat].ks, O.materials[wmat].ks],
        }
    )
)

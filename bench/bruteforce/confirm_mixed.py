"""The independent finite-motion check on the synthesiser's mixed rows.

    .venv/bin/python bench/bruteforce/confirm_mixed.py --catalogue DIR --target 2T1R
        [--json FILE]

``DIR`` is a ``synthesize --mixed --out`` folder.  Every accepted row with legs of
different branch types (a non-empty ``leg_classes`` column) is read from its mechanism
file as the brute force reads any row (``gapoc_rows``: C → R and P on one axis, U → two
R's, S → three R's; Pa and H are outside) and judged by this folder's own finite-motion
check (``motion.finite_motion``: two random walks, DOF and platform type at the poses
reached; ``local_motion.local_dof``: the real motion near the walk's pose).  A row is
*confirmed* when both walks agree, its DOF is the target's dimension, its type is the
target and its real motion has that many freedoms.

This checks that the mixed rows are right, not that they are all there: the enumeration
(``enumeration.py``) builds symmetric mechanisms only, so no mixed family is compared.

Examples
--------
>>> rows = [{"leg_classes": "", "legs": None, "outside": ""},
...         {"leg_classes": "3×[t^3; r^0] (8 types)", "legs": None, "outside": "joint type Pa"}]
>>> [r["outside"] for r in mixed_rows(rows)]
['joint type Pa']
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

import enumeration  # noqa: E402
import gapoc_rows  # noqa: E402
import local_motion  # noqa: E402
import motion  # noqa: E402

__all__ = ["mixed_rows", "judge", "main"]


def mixed_rows(rows):
    """The rows of a catalogue whose legs are different branch types."""
    return [row for row in rows if row.get("leg_classes")]


def judge(row, target) -> str:
    """``confirmed``, or why the independent check disagrees with the row; '' outside."""
    if row["legs"] is None:
        return ""
    a, b = enumeration.parse_target(target)
    verdict = motion.finite_motion(row["legs"], seed=1)
    if not verdict.agreed:
        return "walks disagree"
    if verdict.dof != a + b or verdict.type != target:
        return f"{verdict.type}, DOF {verdict.dof}"
    real, first = local_motion.local_dof(row["legs"], seed=1)
    if real is not None and real != first:
        return f"{local_motion.FIRST_ORDER_ONLY}: real DOF {real} of {first}"
    return "confirmed"


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--catalogue", required=True, help="a synthesize --mixed --out folder")
    parser.add_argument("--target", required=True)
    parser.add_argument("--json", help="write the verdicts here")
    args = parser.parse_args(argv)
    start = time.time()
    rows = [r for r in mixed_rows(gapoc_rows.read_catalogue(args.catalogue))
            if r["type"] == args.target]
    verdicts = [{"id": r["id"], "structure": r["structure"], "outside": r["outside"],
                 "check": judge(r, args.target)} for r in rows]
    inside = [v for v in verdicts if not v["outside"]]
    confirmed = sum(v["check"] == "confirmed" for v in inside)
    print(f"{args.target}: {len(verdicts)} mixed rows, {len(inside)} inside the vocabulary, "
          f"{confirmed} confirmed by the independent check")
    for v in inside:
        if v["check"] != "confirmed":
            print(f"  {v['id']} {v['structure']}   [{v['check']}]")
    outside = sorted({v["outside"] for v in verdicts if v["outside"]})
    print("outside the vocabulary: " + ("; ".join(outside) or "none"))
    print(f"({time.time() - start:.0f} s)")
    if args.json:
        Path(args.json).write_text(json.dumps(verdicts, ensure_ascii=False, indent=1),
                                   encoding="utf-8")
    return 0 if confirmed == len(inside) else 1


if __name__ == "__main__":
    sys.exit(main())

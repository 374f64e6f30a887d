"""Accidents and minimality of a synthesis: the measurements of the genericity work.

For each target, synthesise at ``--max-joints`` (``jobs=1``) and report the
rows, the rows rejected by verification, and the *accident count*: rows whose
mechanism has a leg with a right angle between two axes that its structure
does not state (nor imply through an assembly condition: an axis ∥ d and an
axis ⊥ d of one leg are stated ⊥).  The count is measured on the mechanism
itself, exactly, with the structure text read back by the notation's parser;
it does not ask the builder that made the mechanism.

    GAPOC_CACHE=/tmp/cache python bench/genericity.py 3T0R 2T1R 1T2R --max-joints 4

Prints one JSON line per target (``--out DIR`` also writes each catalogue).
"""

from __future__ import annotations

import argparse
import json
import time
from itertools import combinations

from gapoc.mechanism import branch_pairs
from gapoc.notation import parse_structure
from gapoc.structure import axis_table, plan_structure


def unstated_right_angles(structure_text: str, mechanism) -> list[str]:
    """Pairs of axes of one leg at a right angle that the structure does not state.

    >>> from gapoc.notation import build_mechanism
    >>> unstated_right_angles("R-R-R; 1⊥3", build_mechanism("R-R-R; 1⊥3", seed=1))
    []
    """
    plan = plan_structure(parse_structure(structure_text))
    resolved = plan.resolved
    found = []
    for b, (pattern, branch) in enumerate(zip(plan.structure.branches, mechanism.branches)):
        table = axis_table(pattern.joints)
        pairs = branch_pairs(branch)
        axes = [(a, pairs[a - 1].direction) for a, (_, kind) in enumerate(table, start=1)
                if kind != "S"]
        for (a1, d1), (a2, d2) in combinations(axes, 2):
            r1, r2 = resolved.direction[("a", b, a1)], resolved.direction[("a", b, a2)]
            if r1 == r2 or sum(x * y for x, y in zip(d1, d2)) != 0:
                continue
            if frozenset((r1, r2)) not in resolved.perpendicular:
                found.append(f"leg {b + 1}: axis {a1} ⊥ axis {a2}")
    return found


def measure(target: str, max_joints: int, out: str | None = None) -> dict:
    import gapoc

    start = time.perf_counter()
    catalogue = gapoc.synthesize(target, max_joints=max_joints, jobs=1)
    seconds = round(time.perf_counter() - start, 1)
    accidents = [row.structure for row in catalogue.rows
                 if unstated_right_angles(row.structure, row.mechanism)]
    if out:
        catalogue.write(f"{out}/{target}", keep_rejected=True)
    counts = catalogue.counts
    return {"target": target, "max_joints": max_joints, "rows": len(catalogue.rows),
            "rejected_by_verification": counts["rejected_by_verification"],
            "candidate_mechanisms": counts["candidate_mechanisms"],
            "assemblies_evaluated": counts["assemblies_evaluated"],
            "accidents": len(accidents), "accident_rows": accidents, "seconds": seconds}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("targets", nargs="+")
    parser.add_argument("--max-joints", type=int, default=4)
    parser.add_argument("--out", default=None)
    args = parser.parse_args()
    for target in args.targets:
        print(json.dumps(measure(target, args.max_joints, args.out), ensure_ascii=False),
              flush=True)


if __name__ == "__main__":
    main()

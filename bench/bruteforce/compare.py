"""Compare the brute force with the synthesiser's catalogue for one target.

    .venv/bin/python bench/bruteforce/compare.py --target 2T1R --max-joints 4
        [--catalogue DIR] [--legs N] [--jobs N] [--json FILE] [--no-cache]

Without ``--catalogue`` it runs ``python -m gapoc.synth`` (the installed synthesiser, as
a separate process) into the cache folder.  It prints:

* brute force: rows screened out (first-order mobility too low at home), closed
  candidates judged by finite motion, valid rows, minimal families;
* gapoc: accepted rows, rows inside the vocabulary, rows the independent finite-motion
  check confirms (on gapoc's own instance); a confirmed row is read
  by ``local_motion`` too, and one mobile to first order only is listed;
* families without a gapoc row (a family: a minimal valid row, up to the order of
  commuting joints); the ones where gapoc has only stronger rows are marked;
  each with its ``local_motion`` reading (the dimension of its real motion near the
  walk's pose; a row mobile to first order only is no family);
* twins: gapoc rows that are one kinematic chain (the same normal form of the geometry
  that holds over the motion);
* non-minimal gapoc rows: a valid brute-force row of the same chain holds fewer relations;
* gapoc rows that are not a valid brute-force row, with the independent check on
  gapoc's own instance and the number of common directions its assembly needs (the
  enumeration has one).

A gapoc row is read from its mechanism file: the relations measured on its instance
(exactly) and kept over the motion (numerically), not the text of its structure.
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

import enumeration  # noqa: E402
import families  # noqa: E402
import gapoc_rows  # noqa: E402
import geometry  # noqa: E402
import local_motion  # noqa: E402
import motion  # noqa: E402

__all__ = ["brute_force", "judge_gapoc_rows", "compare", "run_synthesiser", "main"]


def _key(word, atoms):
    return families.normal_form(tuple(word), [tuple(a) for a in atoms])


def brute_force(target, max_joints=4, n_legs=None, jobs=1, cache=True):
    """The brute force's rows, its valid rows and its families (one minimal row each).

    A row the enumeration judged valid at first order is valid only when its real
    motion has the same DOF (:func:`local_motion.real_verdict`); the others are listed
    under ``first_order_only`` and take no part in the families.
    """
    n_legs = n_legs or enumeration.default_legs(target)
    rows = enumeration.enumerate_rows(target, max_joints, n_legs, jobs=jobs, cache=cache)
    judged = [(r, local_motion.real_verdict(r, n_legs)) for r in rows if r["valid"]]
    shaky = [dict(r, real_motion=verdict) for r, verdict in judged
             if local_motion.is_first_order_only(verdict)]
    valid = [dict(r, real_motion=verdict) for r, verdict in judged
             if not local_motion.is_first_order_only(verdict)]
    keep = families.minimal([(r["word"], r["atoms"]) for r in valid])
    fams = {}
    for i in keep:
        fams.setdefault(_key(valid[i]["word"], valid[i]["atoms"]), valid[i])
    return {"rows": rows, "valid": valid, "families": fams, "first_order_only": shaky}


def judge_gapoc_rows(rows, target):
    """Add ``word``, ``home_atoms``, ``atoms`` (kept by the motion), ``key`` and the
    independent verdict to every catalogue row inside the vocabulary."""
    a, b = enumeration.parse_target(target)
    for row in rows:
        row.update(key=None, check="")
        if row["legs"] is None:
            continue
        try:
            home = geometry.mechanism_atoms(row["legs"])
        except geometry.OutsideVocabulary as error:
            row["outside"] = str(error)
            continue
        v = motion.finite_motion(row["legs"], seed=1, atoms=home)
        row["word"] = [j[0] for j in row["legs"][0]]
        row["home_atoms"], row["atoms"] = sorted(home), sorted(v.kept)
        row["key"] = _key(row["word"], v.kept)
        row["directions"] = geometry.common_directions(row["legs"])
        row["text"] = enumeration.row_text(row["word"], v.kept)
        ok = v.agreed and v.dof == a + b and v.type == target
        row["check"] = "confirmed" if ok else (
            "walks disagree" if not v.agreed else f"{v.type}, DOF {v.dof}")
        if ok:
            real, first = local_motion.local_dof(row["legs"], seed=1)
            if real is not None and real != first:
                row["check"] = f"{local_motion.FIRST_ORDER_ONLY}: real DOF {real} of {first}"
    return rows


def compare(brute, gapoc):
    """The comparison as plain lists (see the module's docstring).  Every family without
    a gapoc row carries the reading :func:`brute_force` made of it (``real_motion``:
    ``smooth`` or ``undecided``; first-order-only rows are no families)."""
    inside = [r for r in gapoc if r["key"] is not None]
    gapoc_keys = {}
    for r in inside:
        gapoc_keys.setdefault(r["key"], []).append(r)
    valid_pairs = [(r["word"], r["atoms"]) for r in brute["valid"]]
    valid_keys = {_key(w, a) for w, a in valid_pairs}
    missing = []
    for key, row in sorted(brute["families"].items()):
        if key in gapoc_keys:
            continue
        stronger = [g["id"] for g in inside if families.weaker_exists(
            g["word"], g["atoms"], [(row["word"], row["atoms"])])]
        missing.append({"family": row["text"], "gapoc_stronger_rows": stronger,
                        "real_motion": row.get("real_motion", "")})
    twins = [[(r["id"], r["structure"]) for r in group]
             for key, group in sorted(gapoc_keys.items()) if len(group) > 1]
    non_minimal = []
    index = families.writing_index(valid_pairs)
    for r in inside:
        if not families.weaker_exists(r["word"], r["atoms"], index):
            continue
        weaker = [w for w in brute["valid"] if len(w["word"]) == len(r["word"]) and
                  families.weaker_exists(r["word"], r["atoms"], [(w["word"], w["atoms"])])]
        if weaker:
            non_minimal.append({"id": r["id"], "structure": r["structure"], "geometry": r["text"],
                                "weaker": sorted({w["text"] for w in weaker})[:3]})
    unmatched = [{"id": r["id"], "structure": r["structure"], "geometry": r["text"],
                  "check": r["check"], "directions": r["directions"]}
                 for r in inside if r["key"] not in valid_keys]
    return {
        "counts": {
            "brute_screened": sum(r["screened"] for r in brute["rows"]),
            "brute_candidates": sum(not r["screened"] for r in brute["rows"]),
            "brute_valid": len(brute["valid"]),
            "brute_first_order_only": len(brute.get("first_order_only", ())),
            "families": len(brute["families"]), "gapoc_rows": len(gapoc),
            "gapoc_inside_vocabulary": len(inside),
            "gapoc_confirmed": sum(r["check"] == "confirmed" for r in inside),
            "gapoc_first_order_only": [(r["id"], r["structure"], r["check"]) for r in inside
                                       if local_motion.is_first_order_only(r["check"])],
            "families_missing": len(missing),
            "twin_groups": len(twins),
            "twin_rows": sum(len(t) - 1 for t in twins), "gapoc_non_minimal": len(non_minimal),
            "gapoc_not_brute_valid": len(unmatched),
            "gapoc_not_brute_valid_one_direction": sum(r["directions"] <= 1 for r in unmatched)},
        "missing": missing, "twins": twins, "non_minimal": non_minimal,
        "unmatched": unmatched,
        "outside": sorted({r["outside"] for r in gapoc if r["key"] is None}),
    }


def run_synthesiser(target, max_joints, n_legs, out_root):
    """Run ``python -m gapoc.synth`` once per (target, options, commit); return its folder."""
    commit = subprocess.run(["git", "rev-parse", "--short", "HEAD"], capture_output=True,
                            text=True, cwd=Path(__file__).resolve().parent).stdout.strip()
    out = Path(out_root) / f"catalogue-{commit or 'nogit'}-{target}-j{max_joints}-n{n_legs}"
    if not (out / "catalogue.csv").is_file():
        subprocess.run([sys.executable, "-m", "gapoc.synth", "--target", target,
                        "--max-joints", str(max_joints), "--branches", str(n_legs),
                        "--jobs", "1", "--quiet", "--out", str(out)], check=True)
    return out


def _print(result, target, seconds):
    c = result["counts"]
    print(f"{target}: brute force {c['brute_screened']} screened out, "
          f"{c['brute_candidates']} closed candidates judged by finite motion, "
          f"{c['brute_valid']} valid rows ({c['brute_first_order_only']} more valid at first "
          f"order only: their real motion has fewer freedoms), {c['families']} minimal families")
    print(f"gapoc: {c['gapoc_rows']} rows, {c['gapoc_inside_vocabulary']} inside the "
          f"vocabulary, {c['gapoc_confirmed']} confirmed by the independent check, "
          f"{len(c['gapoc_first_order_only'])} mobile to first order only")
    for i, structure, check in c["gapoc_first_order_only"]:
        print(f"  {i} {structure}   [{check}]")
    print(f"families without a gapoc row: {c['families_missing']} (rows mobile to first "
          "order only are no families)")
    for m in result["missing"]:
        extra = f"   (gapoc has only stronger rows: {', '.join(m['gapoc_stronger_rows'][:4])})" \
            if m["gapoc_stronger_rows"] else ""
        real = f"   [{m['real_motion']}]" if m["real_motion"] else ""
        print(f"  {m['family']}{extra}{real}")
    print(f"twins: {c['twin_groups']} groups, {c['twin_rows']} rows more than one per chain")
    for group in result["twins"]:
        print("  " + "  =  ".join(f"{i} {s}" for i, s in group))
    print(f"non-minimal gapoc rows: {c['gapoc_non_minimal']}")
    for r in result["non_minimal"]:
        print(f"  {r['id']} {r['structure']}   geometry {r['geometry']}   weaker: "
              f"{'; '.join(r['weaker'])}")
    print(f"gapoc rows that are no valid brute-force row: {c['gapoc_not_brute_valid']}, "
          f"{c['gapoc_not_brute_valid_one_direction']} of them with at most one common "
          "direction (the others need several: outside the enumeration)")
    for r in result["unmatched"]:
        print(f"  {r['id']} {r['structure']}   geometry {r['geometry']}   check: {r['check']}"
              f"   common directions: {r['directions']}")
    print("outside the vocabulary: " + "; ".join(result["outside"]))
    print(f"({seconds:.0f} s)")


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--target", required=True)
    parser.add_argument("--max-joints", type=int, default=4)
    parser.add_argument("--legs", type=int)
    parser.add_argument("--catalogue", help="a synthesize --out folder (else it is run)")
    parser.add_argument("--jobs", type=int, default=1)
    parser.add_argument("--json", help="write the comparison here")
    parser.add_argument("--no-cache", action="store_true")
    args = parser.parse_args(argv)
    start = time.time()
    n_legs = args.legs or enumeration.default_legs(args.target)
    brute = brute_force(args.target, args.max_joints, n_legs, args.jobs, not args.no_cache)
    folder = args.catalogue or run_synthesiser(
        args.target, args.max_joints, n_legs,
        os.environ.get("BRUTEFORCE_CACHE", "/tmp/gapoc-bruteforce"))
    gapoc = judge_gapoc_rows(gapoc_rows.read_catalogue(folder), args.target)
    result = compare(brute, gapoc)
    seconds = time.time() - start
    result["seconds"] = seconds
    _print(result, args.target, seconds)
    if args.json:
        Path(args.json).write_text(json.dumps(result, ensure_ascii=False, indent=1,
                                              default=list), encoding="utf-8")
    return 0


if __name__ == "__main__":
    sys.exit(main())

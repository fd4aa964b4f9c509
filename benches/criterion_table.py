"""Prints criterion's median estimates as a Markdown table, pairing ``*_heap`` and
``*_fixed`` runs of benches/storage.rs (ratio = heap / fixed, > 1: fixed is faster).

    python3 benches/criterion_table.py [target/criterion]
"""

import json
import pathlib
import sys


def median_ns(d: pathlib.Path) -> float:
    est = json.loads((d / "new" / "estimates.json").read_text())
    return float(est["median"]["point_estimate"])


def main() -> None:
    root = pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else "target/criterion")
    runs = {d.name: median_ns(d) for d in sorted(root.iterdir()) if (d / "new" / "estimates.json").exists()}
    pairs = sorted(k[: -len("_heap")] for k in runs if k.endswith("_heap") and k[: -len("_heap")] + "_fixed" in runs)
    if pairs:
        print("| benchmark | heap | fixed | heap / fixed |")
        print("|---|---|---|---|")
        for k in pairs:
            h, f = runs[k + "_heap"], runs[k + "_fixed"]
            print(f"| {k} | {h:.1f} ns | {f:.1f} ns | {h / f:.2f} |")
    else:
        print("| benchmark | median |")
        print("|---|---|")
        for k, v in runs.items():
            print(f"| {k} | {v:.1f} ns |")


if __name__ == "__main__":
    main()

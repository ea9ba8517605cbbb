#!/usr/bin/env python3
"""The "Results (bench-summary, one run)" tables of BENCHMARKS.md from one run
of bench-summary: its JSON lines (stdout) and its floor table (stderr).

    bench-summary > run.jsonl 2> run.err
    python3 mechgen/bench/scripts/results-tables.py run.jsonl run.err

One table per mechanism, one row per function in the order of the run:
the generated code in f64 and f32, the other methods with their ratio to the
generated f64 code, and the operation count and floor of the stderr table.
"""
import json
import sys

MAIN = ["interpreter", "dynamic", "k"]


def fmt(ns):
    return f"{ns:,.0f}" if ns >= 100 else f"{ns:.1f}"


def main(jsonl, err):
    rows = [json.loads(line) for line in open(jsonl) if line.strip()]
    floors = {}
    for line in open(err):
        cells = [c.strip() for c in line.split("|")]
        if len(cells) == 8 and cells[0] != "mechanism":
            m, f, ops, peak, scalar, _, rp, rs = cells
            floors[(m, f)] = (ops, f"{float(peak):.1f} / {float(scalar):.1f}", f"{rp}, {rs}")
    ns = {(r["mechanism"], r["function"], r["method"]): r["median_ns"] for r in rows}
    fast = {(r["mechanism"], r["function"], r["method"]): r.get("fastest_ns") for r in rows}
    mechanisms, functions = [], {}
    for r in rows:
        m, f = r["mechanism"], r["function"]
        if m not in mechanisms:
            mechanisms.append(m)
            functions[m] = []
        base = f[:-4] if f.endswith("_f32") else f
        if base not in functions[m]:
            functions[m].append(base)
    for m in mechanisms:
        print(f"#### {m}\n")
        print("| function | generated f64 | generated f32 | interpreter | dynamic (nalgebra) | k "
              "| other methods | ops (add mul div sin_cos sqrt atan2) | floor: peak / scalar, ns "
              "| measured / floor (peak, scalar) |")
        print("|---|---:|---:|---:|---:|---:|---|---|---:|---:|")
        for f in functions[m]:
            gen = ns.get((m, f, "generated"))
            f32 = ns.get((m, f + "_f32", "generated"))
            cells = [fmt(gen) if gen else "", fmt(f32) if f32 else ""]
            for method in MAIN:
                v = ns.get((m, f, method))
                cells.append(f"{fmt(v)} ({v / gen:.1f}×)" if v and gen else (fmt(v) if v else ""))
            others = [
                (method, v) for (mm, ff, method), v in ns.items()
                if mm == m and ff == f and method not in MAIN + ["generated"]
            ]
            cells.append(", ".join(
                f"{method} {fmt(v)}" + (f" ({v / gen:.2f}×)" if gen else "") for method, v in others))
            ops, floor, ratio = floors.get((m, f), ("", "", ""))
            cells += [ops, floor, ratio]
            print(f"| {f} | " + " | ".join(cells) + " |")
        print()
    print("#### The control step against the pose + J̄ it uses (same run)\n")
    print("Medians, and the ratio of the fastest batches. Where n_p < r the step takes C "
          "from the same body as the pose and J̄ (`+ C`), and its ratio to that is "
          "given too.\n")
    print("| mechanism | pose + J̄ | pose + J̄ + C | control_step | control_step(warm) "
          "| ratio (warm) | ratio (warm, fastest) | tracking | ratio (tracking) "
          "| f32: pose + J̄ | control_step_f32 | ratio |")
    print("|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|")
    for m in mechanisms:
        key = lambda f: (m, f, "generated")
        base = ns.get(key("task_pose+reduced_jacobian"))
        with_c = ns.get(key("task_pose+reduced_jacobian+consistency"))
        cold = ns.get(key("control_step"))
        warm = ns.get(key("control_step(warm)"))
        b32 = ns.get(key("task_pose+reduced_jacobian_f32"))
        c32 = ns.get(key("control_step_f32"))
        track = ns.get(key("control_step(warm, tracking)"))
        if base and cold and warm and b32 and c32:
            ratio = f"{warm / base:.2f}×" + (f" ({warm / with_c:.2f}× of + C)" if with_c else "")
            fb, fw = fast.get(key("task_pose+reduced_jacobian")), fast.get(key("control_step(warm)"))
            fr = f"{fw / fb:.2f}×" if fb and fw else ""
            tr = f"{track / base:.2f}×" if track else ""
            print(f"| {m} | {fmt(base)} | {fmt(with_c) if with_c else ''} | {fmt(cold)} | {fmt(warm)} "
                  f"| {ratio} | {fr} | {fmt(track) if track else ''} | {tr} "
                  f"| {fmt(b32)} | {fmt(c32)} | {c32 / b32:.2f}× |")
    print()


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    main(sys.argv[1], sys.argv[2])

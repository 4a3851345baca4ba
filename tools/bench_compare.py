#!/usr/bin/env python3
"""Run hydrofrac's Google Benchmark suites, compare every benchmark with bench/baseline.json
and check the performance targets of the performance issue on figures from this one run.

    tools/bench_compare.py                 # quick set (~20 min on two cores), compare, check
    tools/bench_compare.py --all           # also the long cases (sor at nx = 316, 10^6
                                           # particle time to solution, full scene run)
    tools/bench_compare.py --filter lattice_forces
    tools/bench_compare.py --repetitions 3 # each benchmark's fastest of three (~3x as long)
    tools/bench_compare.py --results r.json    # compare saved results, run nothing
    tools/bench_compare.py --update        # write the results as the new baseline

Columns: time is the wall time per iteration; 'vs base' is baseline time / this time
(> 1: faster than the baseline); bw is the fraction of the roofline probe's bandwidth (STREAM
triad, measured in the same process at the same thread count) for the minimal traffic each
benchmark documents; GHz is the core's clock just after the benchmark (a chain of dependent
adds, one cycle each) and add/c the independent adds per cycle the thread got then (four
chains: up to four on Zen 3, fewer when another thread shares the core's units, which the
dependent chain does not see; on a shared VM either can change within minutes and sets the
speed of every kernel held by its arithmetic); 2-core, on two threads, the slower of two clock
probes run at once (a shared VM's second core can fall short for minutes while the first
keeps its clock: two-thread figures then run as slowly as on one thread, and the script names
the benchmarks after which it read under 85 % of the median clock; it also names those at
whose footprint the two-thread probe gained under 1.5x over one thread in the same process,
stretches where the memory held both threads back). The targets are defined
on a quiet machine: the run counts as quiet if every clock reading lies within 15 % of the
lowest and every adds per cycle reading within 15 % of the highest. Ratios, not absolute
times, are what carry between runs on a shared, noisy machine. Exit status 1 if a target
fails (not if a benchmark is slower than baseline).
"""
import argparse
import json
import os
import platform
import re
import subprocess
import sys
import tempfile
from datetime import datetime, timezone

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
# bench_memory first, each suite in its own process (the memory figures need a fresh one).
SUITES = ["bench_memory", "bench_foundation", "bench_lattice", "bench_coupling", "bench_fluid",
          "bench_simulation", "bench_io"]
UNIT_NS = {"ns": 1.0, "us": 1e3, "ms": 1e6, "s": 1e9}


def run_suites(build, run_all, name_filter, min_time, repetitions=1):
    results = {}
    for suite in SUITES:
        exe = os.path.join(build, "bench", suite)
        if not os.path.exists(exe):
            sys.exit(f"bench_compare: {exe} not found: build with "
                     f"`cmake --preset release && cmake --build --preset release`")
        with tempfile.NamedTemporaryFile(suffix=".json", delete=False) as tmp:
            out = tmp.name
        cmd = [exe, f"--benchmark_out={out}", "--benchmark_out_format=json",
               f"--benchmark_min_time={min_time}"]
        if repetitions > 1 and suite != "bench_memory":  # peak RSS: the first run only
            cmd.append(f"--benchmark_repetitions={repetitions}")
        if name_filter:
            cmd.append(f"--benchmark_filter={name_filter}")
        elif not run_all:
            cmd.append("--benchmark_filter=-_long")
        print(f"== {suite}", flush=True)
        proc = subprocess.run(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
        text = open(out).read()
        os.unlink(out)
        if not text.strip():  # nothing in this suite matched the filter
            continue
        if proc.returncode != 0:
            sys.exit(f"bench_compare: {suite} failed (exit {proc.returncode}): {proc.stderr}")
        data = json.loads(text)
        for b in data.get("benchmarks", []):
            if b.get("run_type") == "aggregate" or b.get("error_occurred"):
                continue
            # Of repeated runs the fastest counts: on a shared machine a disturbance only
            # slows a run down (the roofline probe is a best-of too).
            r = normalise(b)
            if b["name"] not in results or r["real_time_ns"] < results[b["name"]]["real_time_ns"]:
                results[b["name"]] = r
    return results


def normalise(b):
    ns = b["real_time"] * UNIT_NS.get(b.get("time_unit", "ns"), 1.0)
    skip = {"name", "run_name", "run_type", "repetitions", "repetition_index", "threads",
            "iterations", "real_time", "cpu_time", "time_unit", "family_index",
            "per_family_instance_index", "label", "aggregate_name", "aggregate_unit"}
    counters = {k: v for k, v in b.items() if k not in skip and isinstance(v, (int, float))}
    return {"real_time_ns": ns, "iterations": b.get("iterations", 0), "counters": counters,
            "label": b.get("label", "")}


def fmt_time(ns):
    for unit, scale in (("s", 1e9), ("ms", 1e6), ("us", 1e3)):
        if ns >= scale:
            return f"{ns / scale:8.2f} {unit}"
    return f"{ns:8.0f} ns"


def readings(results, counter):
    """A probe's readings over the run (core_GHz, core_adds_per_cycle), ascending."""
    return sorted(r["counters"][counter] for r in results.values() if counter in r["counters"])


def short_second_core(results, median_clock):
    """Name the benchmarks after which the second core fell short: two_core_GHz (the slower of
    two clock probes run at once) under 85 % of the run's median one-core clock. Their
    two-thread figures, and the two-thread targets judged on them, say more about the VM than
    about the code. The quiet verdict above does not count them (it times one core)."""
    two = {n: r["counters"]["two_core_GHz"] for n, r in results.items()
           if "two_core_GHz" in r["counters"]}
    if not two:
        return
    short = sorted(n for n, v in two.items() if v < 0.85 * median_clock)
    print(f"  second core: the two-core clock probe read {min(two.values()):.2f}-"
          f"{max(two.values()):.2f} GHz after {len(two)} benchmarks on two threads; "
          + (f"short (< 85 % of the median clock) after {len(short)}:" if short else
             "never short (all within 85 % of the median clock)"))
    for n in short:
        print(f"      {n} ({two[n]:.2f} GHz)")


LARGE = re.compile(r"/(n|nx):(3162|4096)/")  # the large sizes: footprints far above the L3


def probe_gain(results, name):
    """At a large size on two threads, the roofline probe's gain over one thread at the
    benchmark's footprint in the same process (roofline_GBs of the two runs: each measured
    once per process, footprint and thread count, when first asked for), or None."""
    one = results.get(name.replace("threads:2", "threads:1"))
    two = results.get(name)
    if "threads:2" not in name or not LARGE.search(name) or not one or not two:
        return None
    a, b = one["counters"].get("roofline_GBs", 0), two["counters"].get("roofline_GBs", 0)
    return b / a if a > 0 and b > 0 else None


def slow_memory(results, floor=1.5):
    """Name the two-thread benchmarks at which the probe itself gained under `floor` over one
    thread: in such stretches of a shared VM the memory, not the second core's clock (which
    short_second_core checks), held both threads back, and every two-thread figure there,
    with the two-thread targets judged on it, says more about the VM than about the code."""
    gains = {n: g for n in results if (g := probe_gain(results, n)) is not None}
    if not gains:
        return
    slow = sorted(n for n, g in gains.items() if g < floor)
    print(f"  memory on two threads: at the large sizes the probe gained {min(gains.values()):.2f}-"
          f"{max(gains.values()):.2f}x over one thread at the footprints of {len(gains)} "
          "benchmarks; " + (f"under {floor}x at {len(slow)}:" if slow else
                            f"never under {floor}x"))
    for n in slow:
        print(f"      {n} ({gains[n]:.2f}x)")


def table(results, baseline):
    print(f"\n{'benchmark':72s} {'time':>11s} {'baseline':>11s} {'vs base':>8s} {'bw':>6s}"
          f" {'GHz':>5s} {'add/c':>5s} {'2-core':>6s}")
    for name in sorted(results):
        r = results[name]
        base = baseline.get(name)
        b_txt = fmt_time(base["real_time_ns"]) if base else "-"
        ratio = f"{base['real_time_ns'] / r['real_time_ns']:7.2f}x" if base else "-"
        bw = r["counters"].get("bw_fraction")
        bw_txt = f"{bw:6.2f}" if bw is not None else ""
        probes = [r["counters"].get(c) for c in ("core_GHz", "core_adds_per_cycle")]
        probe_txt = " ".join(f"{v:5.2f}" if v is not None else " " * 5 for v in probes)
        two = r["counters"].get("two_core_GHz")
        probe_txt += f" {two:6.2f}" if two is not None else ""
        print(f"{name:72s} {fmt_time(r['real_time_ns']):>11s} {b_txt:>11s} {ratio:>8s} {bw_txt:>6s}"
              f" {probe_txt}")


def find(results, pattern):
    rx = re.compile(pattern)
    return {n: r for n, r in results.items() if rx.search(n)}


def targets(results):
    """[(target, measured text, ok or None when not measured)]"""
    out = []

    def bw_target(title, pattern, floor):
        hits = find(results, pattern)
        if not hits:
            out.append((title, "not measured", None))
            return
        worst = min(hits.items(), key=lambda kv: kv[1]["counters"].get("bw_fraction", 0))
        val = worst[1]["counters"].get("bw_fraction", 0)
        out.append((title, f"lowest {val:.2f} ({worst[0]})", val >= floor))

    bw_target("spring forces >= 10^6 particles: >= 50 % of probe",
              r"^BM_(lattice_forces|bond_forces_two_pass)/nx:(1000|3162)/", 0.5)
    bw_target("spring forces, stencil (perfect lattice) >= 10^6 particles: >= 50 % of probe",
              r"^BM_stencil_forces/nx:(1000|3162)/", 0.5)
    bw_target("relaxation sweep (cg iteration) >= 10^6 particles: >= 50 % of probe",
              r"^BM_cg_iteration/nx:(1000|3162)/", 0.5)
    bw_target("relaxation sweep (cg iteration, stencil) >= 10^6 particles: >= 50 % of probe",
              r"^BM_cg_iteration_stencil/nx:(1000|3162)/", 0.5)
    bw_target("relaxation sweep (sor, all colours) >= 10^6 particles: >= 50 % of probe",
              r"^BM_sor_sweep(_csr)?/nx:(1000|3162)/", 0.5)
    for axis in ("x", "y"):
        hits = find(results, rf"^BM_thomas_{axis}<\d+>/n:4096/")
        if not hits:
            out.append((f"Thomas {axis} at 4096^2: >= 35 %", "not measured", None))
            continue
        for th in (1, 2):
            sub = {n: r for n, r in hits.items() if f"threads:{th}/" in n}
            if not sub:
                continue
            best = max(sub.items(), key=lambda kv: kv[1]["counters"].get("bw_fraction", 0))
            val = best[1]["counters"]["bw_fraction"]
            out.append((f"Thomas {axis} at 4096^2, {th} thread(s): >= 35 % of probe",
                        f"{val:.2f} ({best[0]})", val >= 0.35))
    for th in (1, 2):
        r = results.get(f"BM_adi_step/n:1024/threads:{th}/real_time")
        if r:
            # the step's time over three passes over its 81 bytes per node at the probe's rate
            probe = r["counters"].get("roofline_GBs", float("nan")) * 1e9
            v = r["real_time_ns"] * 1e-9 / (3 * 81 * 1024 * 1024 / probe)
            out.append((f"ADI step at 1024^2, {th} thread(s): <= 2x three streaming passes",
                        f"{v:.2f}x", v <= 2.0))
    # Two threads against one on the large kernels.
    speedups = []
    for name, r in results.items():
        m = re.match(r"^(BM_[^/]+)/(n|nx):(\d+)/threads:2/real_time$", name)
        if not m or m.group(3) not in ("3162", "4096"):
            continue
        one = results.get(name.replace("threads:2", "threads:1"))
        if one:
            speedups.append((one["real_time_ns"] / r["real_time_ns"], name))
    if speedups:
        # the best lockstep width of each Thomas/ADI family counts, not every width
        fam = {}
        for s, n in speedups:
            key = re.sub(r"<\d+>", "", n)
            if key not in fam or s > fam[key][0]:
                fam[key] = (s, n)
        worst = min(fam.values())
        # For reading it: how much the memory itself gained, the probe at that footprint.
        c2 = results[worst[1]]["counters"]
        c1 = results[worst[1].replace("threads:2", "threads:1")]["counters"]
        two, one = c2.get("roofline_GBs", 0), c1.get("roofline_GBs", 0)
        probe = f", the probe there {two / one:.2f}x" if one > 0 and two > 0 else ""
        c1, c2 = c1.get("core_GHz"), c2.get("core_GHz")
        if c1 and c2:
            probe += f", core {c1:.2f} / {c2:.2f} GHz"
        # The same where the memory gave two threads their speed (slow_memory).
        fair = [v for v in fam.values() if (g := probe_gain(results, v[1])) and g >= 1.5]
        if fair and min(fair) != worst:
            probe += (f"; where the probe gained >= 1.5x: lowest {min(fair)[0]:.2f}x "
                      f"({min(fair)[1]})")
        out.append(("2 threads vs 1 on the large kernels: >= 1.7x",
                    f"lowest {worst[0]:.2f}x ({worst[1]}{probe})", worst[0] >= 1.7))
    one = results.get("BM_point_source_step/nx:100/threads:1/real_time")
    two = results.get("BM_point_source_step/nx:100/threads:2/real_time")
    if one and two:
        s = one["real_time_ns"] / two["real_time_ns"]
        out.append(("coupled step at the paper's size: Threads (2) >= Serial (1 thread)",
                    f"{s:.2f}x", s >= 1.0))
    for th in (1, 2):  # the target is on the machine's two cores; one thread for information
        sor = results.get(f"BM_bench_r1/nx:100/scheme:0/threads:{th}/iterations:1/real_time")
        cg = results.get(f"BM_bench_r1/nx:100/scheme:1/threads:{th}/iterations:1/real_time")
        if sor and cg:
            s = sor["real_time_ns"] / cg["real_time_ns"]
            out.append((f"BENCH-R1 nx=100, {th} thread(s): cg >= 30x sooner than sor",
                        f"{s:.1f}x", (s >= 30) if th == 2 else None))
    sor = results.get("BM_bench_r1_long/nx:316/scheme:0/threads:2/iterations:1/real_time")
    cg = results.get("BM_bench_r1/nx:316/scheme:1/threads:2/iterations:1/real_time")
    small_sor = results.get("BM_bench_r1/nx:100/scheme:0/threads:2/iterations:1/real_time")
    small_cg = results.get("BM_bench_r1/nx:100/scheme:1/threads:2/iterations:1/real_time")
    if sor and cg and small_sor and small_cg:
        big = sor["real_time_ns"] / cg["real_time_ns"]
        small = small_sor["real_time_ns"] / small_cg["real_time_ns"]
        out.append(("BENCH-R1 gap grows with size (2 threads, nx 100 -> 316)",
                    f"{small:.1f}x -> {big:.1f}x", big > small))
    mem = results.get("BM_memory_per_particle/iterations:1/real_time")
    if mem:
        v = mem["counters"].get("bytes_per_particle", float("nan"))
        out.append(("resident bytes per particle at 10^6 (double, grid included): <= 300",
                    f"{v:.0f} B", v <= 300))
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--build", default=os.path.join(ROOT, "build", "release"))
    ap.add_argument("--baseline", default=os.path.join(ROOT, "bench", "baseline.json"))
    ap.add_argument("--all", action="store_true", help="include the long benchmarks")
    ap.add_argument("--filter", default="", help="Google Benchmark filter regex")
    ap.add_argument("--min-time", default="0.3", help="seconds per benchmark (default 0.3)")
    ap.add_argument("--repetitions", type=int, default=1,
                    help="run each benchmark this many times and keep the fastest")
    ap.add_argument("--results", help="compare these saved results instead of running")
    ap.add_argument("--save", help="also write this run's results to this file")
    ap.add_argument("--update", action="store_true", help="write results as the baseline")
    a = ap.parse_args()

    if a.results:
        with open(a.results) as f:
            results = json.load(f)["benchmarks"]
    else:
        results = run_suites(a.build, a.all, a.filter, a.min_time, a.repetitions)
    baseline = {}
    if os.path.exists(a.baseline):
        with open(a.baseline) as f:
            baseline = json.load(f)["benchmarks"]
    table(results, baseline)
    print("\nTargets (figures from this run):")
    clocks = readings(results, "core_GHz")
    adds = readings(results, "core_adds_per_cycle")
    if clocks:  # the targets are defined on a quiet machine: say whether this run was one
        quiet = clocks[-1] <= 1.15 * clocks[0] and (not adds or adds[0] >= adds[-1] / 1.15)
        adds_txt = (f"; {adds[0]:.2f}-{adds[-1]:.2f} independent adds per cycle, median "
                    f"{adds[len(adds) // 2]:.2f}" if adds else "")
        print(f"  {'quiet' if quiet else 'NOT QUIET'}: the clock probe read "
              f"{clocks[0]:.2f}-{clocks[-1]:.2f} GHz over the run, median "
              f"{clocks[len(clocks) // 2]:.2f}{adds_txt}; {len(clocks)} benchmarks (quiet: "
              f"each within 15 %)")
        short_second_core(results, clocks[len(clocks) // 2])
        slow_memory(results)
    failed = False
    for title, measured, ok in targets(results):
        mark = "  -  " if ok is None else ("PASS " if ok else "FAIL ")
        failed |= ok is False
        print(f"  {mark} {title}: {measured}")
    doc = {"machine": {"host": platform.node(), "cpus": os.cpu_count(),
                       "processor": platform.processor() or platform.machine(),
                       "date": datetime.now(timezone.utc).strftime("%Y-%m-%dT%H:%M:%SZ")},
           "benchmarks": results}
    if a.save:
        with open(a.save, "w") as f:
            json.dump(doc, f, indent=1, sort_keys=True)
    if a.update:
        merged = dict(baseline)
        merged.update(results)
        doc["benchmarks"] = merged
        with open(a.baseline, "w") as f:
            json.dump(doc, f, indent=1, sort_keys=True)
        print(f"\nwrote {a.baseline} ({len(merged)} benchmarks)")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())

#!/usr/bin/env python3
"""Where the threads of a granfoam run spend their time: reads `perf script -F tid,ip,sym`
(call graphs of a `perf record -g` run) on stdin and prints

* the samples of each thread, the time loop's thread (the one whose stacks hold
  two_phase::run::run) marked;
* the time loop's thread's samples by phase of the step (the outermost of the phases below on
  the stack), and the share of each phase outside every two-part section (team::run2 / map2 /
  join / reserve, par::join, rayon::join): the serial work that leaves the second core idle;
* the serial samples by the first granfoam function on the stack (inlined loops are booked to
  the function they were inlined into), and the other threads' top leaf functions.

Used by scripts/profile-threads.sh; standard library only."""
import collections
import sys

PARALLEL = ("linear::team::run2", "linear::team::map2", "linear::team::join",
            "linear::team::reserve", "linear::par::join", "rayon_core::join::join_context")
PHASES = ("TwoPhaseCase::pressure_corrector", "TwoPhaseCase::alpha_sub_step",
          "TwoPhaseCase::correct_theta", "linsolve::solve_components", "run::move_mesh")
LOOP = "two_phase::run::run"


def read(stream):
    """Samples as (tid, [symbol, ...] innermost first)."""
    samples, tid, stack = [], None, []
    for line in stream:
        if not line.strip():
            if tid is not None:
                samples.append((tid, stack))
            tid, stack = None, []
        elif tid is None:
            tid = int(line.split()[0])
        else:
            parts = line.strip().split(None, 1)
            stack.append(parts[1] if len(parts) > 1 else "?")
    if tid is not None:
        samples.append((tid, stack))
    return samples


def main():
    samples = read(sys.stdin)
    if not samples:
        sys.exit("thread-profile: no samples on stdin")
    per_tid = collections.Counter(t for t, _ in samples)
    loops = collections.Counter(t for t, s in samples if any(LOOP in f for f in s))
    if not loops:
        sys.exit("thread-profile: no stack holds " + LOOP + " (call graphs recorded?)")
    mt = loops.most_common(1)[0][0]
    n = per_tid[mt]
    print(f"samples {len(samples)}; by thread: " + ", ".join(
        f"{t}: {c}" + (" (time loop)" if t == mt else "") for t, c in per_tid.most_common()))
    phase, par, own = collections.Counter(), collections.Counter(), collections.Counter()
    for t, s in samples:
        if t != mt:
            continue
        p = next((q for f in reversed(s) for q in PHASES if q in f), None)
        if p is None:
            p = "TwoPhaseCase::step_with (rest)" if any("TwoPhaseCase::step_with" in f for f in s) \
                else "run loop (rest)" if any(LOOP in f for f in s) else "other"
        phase[p] += 1
        if any(any(k in f for k in PARALLEL) for f in s):
            par[p] += 1
        else:
            g = next((f for f in s if f.startswith("granfoam::")
                      and "{{closure}}" not in f.split("::")[-1]), s[0])
            own[g[:110]] += 1
    serial = n - sum(par.values())
    print(f"time loop's thread: {n} samples, {100 * serial / n:.1f} % outside two-part sections")
    print(f"  {'phase':36s} {'share':>7s} {'serial':>7s}")
    for p, c in phase.most_common():
        print(f"  {p:36s} {100 * c / n:6.1f}% {100 * (c - par[p]) / n:6.1f}%")
    print("  serial samples by first granfoam function (share of the time loop's thread):")
    for f, c in own.most_common(20):
        print(f"    {100 * c / n:5.1f}%  {f}")
    for t, c in per_tid.most_common():
        if t == mt or c < 0.01 * n:
            continue
        top = collections.Counter(s[0][:70] for tt, s in samples if tt == t)
        print(f"thread {t}: {c} samples ({100 * c / n:.0f} % of the time loop's); top: " + "; ".join(
            f"{f} {100 * k / c:.0f}%" for f, k in top.most_common(4)))


if __name__ == "__main__":
    main()

#!/usr/bin/env python3
"""The estimator's figures of a scenario (issue 13): NIS consistency, P's reaction to the
fault, recovery time and RMS, from `nadc sim` traces of the scenario with and without its
disturbances (same seed).

Usage: estimator_figures.py --nadc BIN --scenario FILE [--seeds 1,2,3] [--set K=V ...]
                            [--check [--rms-max-m M]] [--keep DIR]
       estimator_figures.py --self-test

Figures (per seed), t_d the fault time (disturbance.fault_time_s, 10 s in the paper):
- mean NIS over [60, 180] s of the disturbed run ("after") and of the undisturbed run
  ("before": the robot as it was), each with the 95 % interval of a chi2(2) mean of
  n_eff samples: sum of n_eff independent chi2(2) is chi2(2 n_eff), so the mean lies in
  [chi2_{2n}(0.025), chi2_{2n}(0.975)] / n with n = n_eff. The innovations of an adaptive loop
  are not white (the weights' error is shared by neighbouring samples), so n_eff = n / tau
  with tau = 1 + 2 sum_k rho_k the integrated autocorrelation time of the NIS series (sum up
  to the first k where rho_k < 0.05 or the pair sum turns negative, Geyer's initial positive
  sequence), checked against batch means (batches of 10 tau, at least 8: the variance of
  their mean).
- trace(P): its value just before t_d and its maximum over [t_d, t_d + 10] s (a ratio > 1:
  P rises when the robot changes).
- recovery: the last time after t_d at which the trailing 5 s RMS of err_norm exceeds 1.5x
  (and 2x) the undisturbed run's trailing 5 s RMS at the same time, minus t_d.
- RMS of err_norm over [40, 180] s.

--check asserts, for every seed: both NIS means inside their intervals, P's ratio > 1,
recovery <= 15 s, RMS <= 0.00133 m (the resetting scenario's; --rms-max-m to change); exit 1
naming what failed.
"""
import argparse
import csv
import math
import pathlib
import subprocess
import sys
import tempfile

T_S = 0.05
NIS_WINDOW_S = (60.0, 180.0)
RMS_WINDOW_S = (40.0, 180.0)
RECOVERY_WINDOW_S = 5.0
RECOVERY_MAX_S = 15.0
RMS_MAX_M = 0.00133  # deploy/scenarios/resetting.yaml, README "Results"
Z_975 = 1.959963984540054


def chi2_quantile(p_z: float, dof: float) -> float:
    """Wilson-Hilferty: chi2_dof quantile at the normal quantile z (relative error < 1e-3
    for dof >= 30)."""
    a = 2.0 / (9.0 * dof)
    return dof * (1.0 - a + p_z * math.sqrt(a)) ** 3


def chi2_mean_interval(n_eff: float, dof: int = 2) -> tuple[float, float]:
    """95 % interval of the mean of n_eff independent chi2(dof) values."""
    total = dof * n_eff
    return chi2_quantile(-Z_975, total) / n_eff, chi2_quantile(Z_975, total) / n_eff


def autocorrelation_time(x: list[float]) -> float:
    n = len(x)
    mean = sum(x) / n
    d = [v - mean for v in x]
    c0 = sum(v * v for v in d) / n
    if c0 == 0:
        return 1.0

    def rho(k: int) -> float:
        return sum(d[i] * d[i + k] for i in range(n - k)) / n / c0

    tau, k = 1.0, 1
    while k + 1 < n // 4:
        pair = rho(k) + rho(k + 1)
        if pair < 0:
            break
        tau += 2 * pair
        if rho(k + 1) < 0.05:
            break
        k += 2
    return max(tau, 1.0)


def batch_means_tau(x: list[float], batch: int) -> float:
    """tau from batch means: var(batch mean) * batch / var(x)."""
    n = len(x) // batch
    if n < 4:
        return float("nan")
    means = [sum(x[i * batch:(i + 1) * batch]) / batch for i in range(n)]
    m = sum(means) / n
    var_b = sum((v - m) ** 2 for v in means) / (n - 1)
    mx = sum(x) / len(x)
    var_x = sum((v - mx) ** 2 for v in x) / (len(x) - 1)
    return var_b * batch / var_x if var_x > 0 else float("nan")


def load(path: pathlib.Path) -> dict[str, list[float]]:
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    return {k: [float(r[k]) for r in rows] for k in ("t", "err_norm", "nis", "p_trace")}


def window(tr, column, lo, hi):
    return [v for t, v in zip(tr["t"], tr[column]) if lo <= t <= hi]


def rms(v):
    return math.sqrt(sum(x * x for x in v) / len(v))


def trailing_rms(e, n):
    out, s = [None] * len(e), 0.0
    for i, v in enumerate(e):
        s += v * v
        if i >= n:
            s -= e[i - n] ** 2
        if i >= n - 1:
            out[i] = math.sqrt(max(s, 0.0) / n)
    return out


def recovery_s(disturbed, undisturbed, t_d, factor):
    n = int(round(RECOVERY_WINDOW_S / T_S))
    a, b = trailing_rms(disturbed["err_norm"], n), trailing_rms(undisturbed["err_norm"], n)
    last = t_d
    for t, x, y in zip(disturbed["t"], a, b):
        if t >= t_d and x is not None and y is not None and x > factor * y:
            last = t
    return last - t_d


def nis_figures(tr):
    x = window(tr, "nis", *NIS_WINDOW_S)
    tau = autocorrelation_time(x)
    n_eff = len(x) / tau
    lo, hi = chi2_mean_interval(n_eff)
    mean = sum(x) / len(x)
    batch = max(1, min(int(10 * tau), len(x) // 8))  # batches >> tau, at least 8 of them
    return {"mean": mean, "n": len(x), "tau": tau, "tau_batch": batch_means_tau(x, batch),
            "lo": lo, "hi": hi, "inside": lo <= mean <= hi}


def figures(disturbed, undisturbed, t_d):
    before = [p for t, p in zip(disturbed["t"], disturbed["p_trace"]) if t < t_d][-1]
    after = max(window(disturbed, "p_trace", t_d, t_d + 10.0))
    return {
        "nis_after": nis_figures(disturbed),
        "nis_before": nis_figures(undisturbed),
        "p_before": before, "p_max_after": after, "p_ratio": after / before,
        "recovery_1_5": recovery_s(disturbed, undisturbed, t_d, 1.5),
        "recovery_2": recovery_s(disturbed, undisturbed, t_d, 2.0),
        "rms": rms(window(disturbed, "err_norm", *RMS_WINDOW_S)),
    }


def run(nadc, scenario, seed, sets, out):
    cmd = [nadc, "sim", "--controller", "adaptive", "--scenario", scenario, "--seed",
           str(seed), "--out", str(out)]
    for s in sets:
        cmd += ["--set", s]
    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)
    return load(out / "trace_adaptive.csv")


def fault_time(nadc, scenario, sets):
    cmd = [nadc, "scenario", "--scenario", scenario]
    for s in sets:
        cmd += ["--set", s]
    text = subprocess.run(cmd, check=True, capture_output=True, text=True).stdout
    section = None
    for line in text.splitlines():
        if line and not line.startswith(" ") and line.endswith(":"):
            section = line[:-1]
        elif section == "disturbance" and line.strip().startswith("fault_time_s:"):
            return float(line.split(":")[1].split("#")[0])
    raise SystemExit("no disturbance.fault_time_s in `nadc scenario`")


def describe(seed, f):
    def nis(name, n):
        return (f"NIS {name} mean {n['mean']:.3f} in [{n['lo']:.3f}, {n['hi']:.3f}] "
                f"({n['n']} samples, tau {n['tau']:.1f}, batch-means tau {n['tau_batch']:.1f})"
                f" {'ok' if n['inside'] else 'OUTSIDE'}")
    return (f"seed {seed}: {nis('after fault', f['nis_after'])}; "
            f"{nis('no disturbance', f['nis_before'])}; "
            f"trace(P) {f['p_before']:.4g} before t_d -> max {f['p_max_after']:.4g} in "
            f"[t_d, t_d+10] (x{f['p_ratio']:.3g}); recovery 1.5x {f['recovery_1_5']:.2f} s "
            f"(2x {f['recovery_2']:.2f} s); RMS [40,180] {f['rms']:.5f} m")


def failures(f, rms_max_m):
    out = []
    for name in ("nis_after", "nis_before"):
        if not f[name]["inside"]:
            out.append(f"{name} mean {f[name]['mean']:.3f} outside "
                       f"[{f[name]['lo']:.3f}, {f[name]['hi']:.3f}]")
    if not f["p_ratio"] > 1.0:
        out.append(f"trace(P) does not rise at the fault (x{f['p_ratio']:.3g})")
    if not f["recovery_1_5"] <= RECOVERY_MAX_S:
        out.append(f"recovery {f['recovery_1_5']:.2f} s > {RECOVERY_MAX_S} s")
    if not f["rms"] <= rms_max_m:
        out.append(f"RMS {f['rms']:.5f} m > {rms_max_m} m")
    return out


def self_test():
    # chi2 quantiles: chi2_200(0.975) = 241.058, chi2_200(0.025) = 162.728 (tables)
    lo, hi = chi2_mean_interval(100)
    assert abs(lo * 100 - 162.728) < 0.2 and abs(hi * 100 - 241.058) < 0.2, (lo, hi)
    # white noise: tau about 1; an AR(1) with a = 0.8: tau = (1 + a)/(1 - a) = 9
    import random
    rng = random.Random(1)
    white = [rng.gauss(0, 1) for _ in range(20000)]
    assert 0.8 < autocorrelation_time(white) < 1.2
    ar, v = [], 0.0
    for _ in range(20000):
        v = 0.8 * v + rng.gauss(0, 1)
        ar.append(v)
    assert 7.5 < autocorrelation_time(ar) < 10.5, autocorrelation_time(ar)
    assert 7.0 < batch_means_tau(ar, 90) < 11.0, batch_means_tau(ar, 90)
    # recovery: an error 3x the reference until 12 s, then equal
    t = [i * T_S for i in range(400)]
    ref = {"t": t, "err_norm": [1.0] * 400}
    dist = {"t": t, "err_norm": [3.0 if x < 12.0 else 1.0 for x in t]}
    # the trailing RMS sqrt(9 f + 1 - f) of a window with a fraction f of 3s exceeds 1.5 while
    # f > 1.25 / 8, i.e. until 12 s + 5 s (1 - 1.25 / 8)
    expected = 12.0 + RECOVERY_WINDOW_S * (1 - 1.25 / 8) - 10.0
    assert abs(recovery_s(dist, ref, 10.0, 1.5) - expected) < 2 * T_S, recovery_s(dist, ref, 10.0, 1.5)
    print("self-test: chi2 interval, autocorrelation time, batch means and recovery as expected")
    return 0


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    p.add_argument("--nadc")
    p.add_argument("--scenario")
    p.add_argument("--seeds", default="1")
    p.add_argument("--set", action="append", default=[], dest="sets")
    p.add_argument("--check", action="store_true")
    p.add_argument("--rms-max-m", type=float, default=RMS_MAX_M)
    p.add_argument("--keep")
    p.add_argument("--self-test", action="store_true")
    a = p.parse_args()
    if a.self_test:
        return self_test()
    if not a.nadc or not a.scenario:
        p.error("--nadc and --scenario are required")
    t_d = fault_time(a.nadc, a.scenario, a.sets)
    bad = []
    with tempfile.TemporaryDirectory() as tmp:
        base = pathlib.Path(a.keep or tmp)
        for seed in (int(s) for s in a.seeds.split(",")):
            disturbed = run(a.nadc, a.scenario, seed, a.sets, base / f"seed{seed}")
            undisturbed = run(a.nadc, a.scenario, seed, a.sets + [
                "disturbance.payload_enabled=false", "disturbance.fault_enabled=false"],
                base / f"seed{seed}_undisturbed")
            f = figures(disturbed, undisturbed, t_d)
            print(describe(seed, f), flush=True)
            bad += [f"seed {seed}: {m}" for m in failures(f, a.rms_max_m)]
    if a.check and bad:
        print("NOT MET:\n  " + "\n  ".join(bad))
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())

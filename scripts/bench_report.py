#!/usr/bin/env python3
"""Turns scripts/bench_gpu.sh's results.json into the markdown of docs/bench/gpu-runtime.md.

    python3 scripts/bench_report.py OUT/results.json > docs/bench/gpu-runtime.md

Also accepts a folder of caustics-render --timings JSONs (names = file stems; no card/date then).
Python 3 standard library only (it runs on the device machine too).
"""
import json
import os
import sys

PAPER = "RTX 2060 mobile, depth 1: 1.3 ms per visible light, 1.05 ms per out-of-view light"
# The passes whose cost grows with the lights: every caustic pass of the frame (the photon passes
# of the mixed caustics too), and the illumination-caustic pair alone (the paper's measure).
CAUSTIC_PASSES = ("light_maps", "photon_map", "photon_spheres", "caustic_trace")
ILLUMINATION_PASSES = ("light_maps", "caustic_trace")


def load(path):
    if os.path.isdir(path):
        runs = []
        for f in sorted(os.listdir(path)):
            if f.endswith(".json") and f != "results.json":
                with open(os.path.join(path, f)) as fh:
                    runs.append({"name": f[:-5], "timings": json.load(fh)})
        return {"runs": runs}
    with open(path) as fh:
        return json.load(fh)


def fmt(v, digits=3):
    if v is None:
        return "–"
    if isinstance(v, float):
        return f"{v:.{digits}f}"
    return str(v)


def fit(xs, ys):
    """Least-squares line y = a + b x: (a, b, r2)."""
    n = len(xs)
    if n < 2:
        return None
    mx, my = sum(xs) / n, sum(ys) / n
    sxx = sum((x - mx) ** 2 for x in xs)
    if sxx == 0:
        return None
    b = sum((x - mx) * (y - my) for x, y in zip(xs, ys)) / sxx
    a = my - b * mx
    ss = sum((y - my) ** 2 for y in ys)
    res = sum((y - a - b * x) ** 2 for x, y in zip(xs, ys))
    return a, b, (1.0 - res / ss) if ss > 0 else 1.0


def per_frame(t, key):
    frames = t.get("frames") or 1
    return t.get(key, 0.0) / frames


def caustic_ms(t, passes=CAUSTIC_PASSES):
    p = t.get("passes", {})
    return sum(p.get(k, 0.0) for k in passes)


def main(argv):
    if len(argv) != 2:
        print(__doc__.strip(), file=sys.stderr)
        return 2
    res = load(argv[1])
    runs = res.get("runs", [])
    if not runs:
        print(f"bench_report: {argv[1]}: no runs", file=sys.stderr)
        return 1
    by = {r["name"]: r["timings"] for r in runs}
    first = runs[0]["timings"]
    out = []
    w = out.append
    w("# GPU runtime: per-pass GPU ms (issue 3 §7)")
    w("")
    smi = res.get("nvidia_smi", "").splitlines()
    card = smi[-1] if len(smi) > 1 else "(no nvidia-smi)"
    w(f"- Card (nvidia-smi: {smi[0] if smi else 'name, driver, ...'}): {card}")
    w(f"- Vulkan device: {first.get('device')}; driver: {first.get('driver')}")
    w(f"- Date: {res.get('date', '(not recorded)')}")
    if "device_call" in res:
        env = {k: v for k, v in res.get("env", {}).items() if v}
        w(f"- Device call: `{res['device_call']}` (environment: "
          f"{', '.join(f'{k}={v}' for k, v in env.items()) or 'defaults'}); "
          "binaries, SPIR-V and baked scenes from `scripts/device_bundle.sh`")
    w(f"- Pass ms: **mean GPU ms per timed frame** ({first.get('frames')} timed frames after "
      f"{first.get('warmup_frames', 0)} warm-up frames that are neither timed nor averaged), "
      "GPU timestamps around each pass; the median per frame is in `passes_median` of the JSONs.")
    w("")

    # Per-pass table.
    names = []
    for r in runs:
        for p in r["timings"].get("passes_run", []) + list(r["timings"].get("passes", {})):
            if p not in names:
                names.append(p)
    w("## Per-pass GPU ms")
    w("")
    w("| run | size | map | rays/texel | depth | " + " | ".join(names) + " | total |")
    w("|---|---|---:|---:|---:|" + "---:|" * (len(names) + 1))
    for r in runs:
        t = r["timings"]
        s = t.get("settings", {})
        p = t.get("passes", {})
        cells = [fmt(p.get(n)) for n in names]
        caustics = s.get("caustics", True)
        w(f"| {r['name']} | {t.get('width')}x{t.get('height')} | "
          f"{s.get('map_res') if caustics else '–'} | {s.get('rays_per_texel') if caustics else '–'} | "
          f"{s.get('max_depth') if caustics else '–'} | " + " | ".join(cells) +
          f" | {fmt(sum(p.values()))} |")
    w("")

    # Rays per second against the trace-only baseline.
    base = [r for r in runs if "trace_only_rays" in r["timings"]]
    if base:
        w("## Caustic rays per second against the trace-only baseline")
        w("")
        w("`caustic_trace_only` traces exactly caustic_trace's scene rays (the first segments "
          "from the same texels, jitter and counts; every later segment and exit probe from the "
          "log caustic_trace writes when the baseline is on) with a t-only payload, no shading "
          "and no deposit, in the same frame against the same TLAS. Not replayed: mixed "
          "caustics' photon-sphere tests, which caustic_trace's ms include (`*_nomixed` rows "
          "have none). Runs before 2026-12-25 (third session) replayed the first segments only.")
        w("")
        w("| run | caustic_trace rays/frame | trace-only rays/frame | caustic_trace ms | "
          "trace-only ms | caustic_trace Mrays/s | trace-only Mrays/s | trace-only / caustic_trace "
          "rays/s |")
        w("|---|---:|---:|---:|---:|---:|---:|---:|")
        for r in base:
            t = r["timings"]
            p = t.get("passes", {})
            rps = t.get("rays_per_second", {})
            a, b = rps.get("caustic_trace"), rps.get("caustic_trace_only")
            w(f"| {r['name']} | {per_frame(t, 'rays_traced'):.0f} | "
              f"{per_frame(t, 'trace_only_rays'):.0f} | {fmt(p.get('caustic_trace'))} | "
              f"{fmt(p.get('caustic_trace_only'))} | {fmt(a and a / 1e6, 1)} | "
              f"{fmt(b and b / 1e6, 1)} | {fmt(b / a if a and b else None, 2)} |")
        w("")

    # Per-light cost.
    sweep = {}
    for name, t in by.items():
        for kind in ("vis", "oov", "vis_nomixed", "vis_nomaps", "oov_nomaps"):
            if name.startswith(kind + "_k"):
                sweep.setdefault(kind, {})[int(name[len(kind) + 2:])] = t
    if sweep:
        w("## Per-light cost (depth 1)")
        w("")
        w("Atrium with K lights (`caustics-scenegen --atrium-lights K`: the 4 fixed lights, one of "
          "them culled by the baker, plus K - 4 aisle point lights). `vis`: camera 0 (every "
          "caustic in view); `oov`: a camera that sees none of the caustics (deposits ~0, the "
          "caustic layer ~empty) while every ray is still traced. Caustic ms = "
          f"{' + '.join(CAUSTIC_PASSES)} (the passes the run has).")
        w("")
        w("| K | lights traced | vis caustic ms | oov caustic ms | vis rays/frame | oov rays/frame "
          "| vis deposits/frame | oov deposits/frame | vis caustic mean | oov caustic mean |")
        w("|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|")
        ks = sorted(set(sweep.get("vis", {})) | set(sweep.get("oov", {})))
        for k in ks:
            v, o = sweep.get("vis", {}).get(k), sweep.get("oov", {}).get(k)
            any_t = v or o
            w(f"| {k} | {fmt(any_t.get('lights_traced'), 0)} | {fmt(v and caustic_ms(v))} | "
              f"{fmt(o and caustic_ms(o))} | {fmt(v and per_frame(v, 'rays_traced'), 0)} | "
              f"{fmt(o and per_frame(o, 'rays_traced'), 0)} | "
              f"{fmt(v and v.get('stats', {}).get('deposits', 0.0) / v.get('frames', 1), 0)} | "
              f"{fmt(o and o.get('stats', {}).get('deposits', 0.0) / o.get('frames', 1), 0)} | "
              f"{fmt(v and v.get('caustics_illumination_mean'), 5)} | "
              f"{fmt(o and o.get('caustics_illumination_mean'), 5)} |")
        w("")
        w("Least-squares line caustic ms = intercept + slope K (slope: ms added per light):")
        w("")
        w("| camera | passes | intercept ms | slope ms/light | R² | points |")
        w("|---|---|---:|---:|---:|---:|")
        for kind, label in (("vis", "visible (camera 0)"), ("oov", "out of view"),
                            ("vis_nomaps", "visible, --light-maps off"),
                            ("oov_nomaps", "out of view, --light-maps off")):
            pts = sweep.get(kind, {})
            for passes in (CAUSTIC_PASSES, ILLUMINATION_PASSES):
                f = fit(sorted(pts), [caustic_ms(pts[k], passes) for k in sorted(pts)])
                cells = f"{f[0]:.3f} | {f[1]:.3f} | {f[2]:.3f}" if f else "– | – | –"
                w(f"| {label} | {' + '.join(passes)} | {cells} | {len(pts)} |")
        w("")
        w(f"The paper: {PAPER}.")
        w("")
        nm = sweep.get("vis_nomixed", {})
        both = sorted(k for k in nm if k in sweep.get("vis", {}))
        if both:
            # Issue 4 §7: the photon-sphere test's cost per light (mixed on minus --no-mixed).
            w("### Mixed caustics: the sphere test's cost per light (depth 1, camera 0)")
            w("")
            w("caustic_trace ms with mixed caustics on minus the same run with `--no-mixed` "
              "(the second trace against the photon spheres at every deposit), and the photon "
              "passes' own ms:")
            w("")
            w("| K | lights traced | photon records | photon_map ms | photon_spheres ms | "
              "caustic_trace ms (mixed) | caustic_trace ms (--no-mixed) | sphere test ms |")
            w("|---:|---:|---:|---:|---:|---:|---:|---:|")
            extra = []
            for k in both:
                v, n = sweep["vis"][k], nm[k]
                pv, pn = v.get("passes", {}), n.get("passes", {})
                d = pv.get("caustic_trace", 0.0) - pn.get("caustic_trace", 0.0)
                extra.append(d)
                w(f"| {k} | {fmt(v.get('lights_traced'), 0)} | "
                  f"{fmt(v.get('photon_records'), 0)} | {fmt(pv.get('photon_map'))} | "
                  f"{fmt(pv.get('photon_spheres'))} | {fmt(pv.get('caustic_trace'))} | "
                  f"{fmt(pn.get('caustic_trace'))} | {fmt(d)} |")
            f = fit(both, extra)
            if f:
                w("")
                w(f"Sphere-test ms = {f[0]:.3f} + {f[1]:.3f} K (R² {f[2]:.3f}, {len(both)} points).")
            w("")

    w("## Commands")
    w("")
    w("Each figure's `caustics-render` command, as run on the device by `scripts/bench_gpu.sh` "
      "(paths: `.devicebin/` from `scripts/device_bundle.sh`; `--out`/`--timings` went to a "
      "temporary folder):")
    w("")
    for r in runs:
        w(f"- {r['name']}: `{r['timings'].get('command', '(not recorded)')}`")
    print("\n".join(out))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))

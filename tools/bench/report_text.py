"""The text of BENCHMARKS.md around the tables: what each section measures and why, the
targets of issues 2 to 4 computed from the run's tables, and the figures measured once
that the README and the code cite. report.py supplies the run's record and results."""
from benchlib import Table, machine_facts
import secondary as secondary_bench
import shadows as shadow_bench


def fmt_load(load):
    return " / ".join(f"{v:.2f}" for v in load) if load else "?"


def minutes(seconds):
    return f"{int(seconds) // 60}m{int(seconds) % 60:02d}s"


def table(results, step, key):
    doc = results.get(step)
    return doc["tables"].get(key) if doc else None


def rows(t, **where):
    """The rows of t (as dicts by column name) whose columns equal `where`."""
    if t is None:
        return []
    out = [dict(zip(t.names, r)) for r in t.rows]
    return [r for r in out if all(r[k] == v for k, v in where.items())]


def span(rs, column, name="scene", fmt="{:.2f}"):
    """'low (name) to high (name)' of a column over rows."""
    lo, hi = min(rs, key=lambda r: r[column]), max(rs, key=lambda r: r[column])
    return f"{fmt.format(lo[column])} ({lo[name]}) to {fmt.format(hi[column])} ({hi[name]})"


# ---- the header ----

def short(subject, width=72):
    return subject if len(subject) <= width else subject[:subject.rfind(" ", 0, width)] + " …"

def header(record):
    m, b = record["machine"], record["build"]
    pk = b.get("packages", {})
    version = lambda name: pk.get(name, "?").split("+")[0].split("-")[0]
    uncommitted = (f" **with uncommitted changes to {', '.join(line[3:] for line in record['uncommitted'])}**"
                   if record["uncommitted"] else "")
    reruns = [(name, st) for name, st in record["steps"].items() if st.get("rerun")]
    rerun_line = "".join(
        f"\n- **Rerun:** step `{name}` at {st['start']} ({minutes(st['seconds'])}), code {st['rerun']['commit']}"
        f"{'' if st['rerun']['commit'] == record['commit'] else ' (not the run' + chr(39) + 's)'} "
        f"(`report.py --rerun {name}`)." for name, st in reruns)
    return f"""# Benchmarks

Written by `tools/bench/run_all.sh` (it runs `tools/bench/report.py`); rerun it rather than
edit this file. Every figure below comes from one run{", but the steps named under Rerun" if reruns else ""}:

- **Code:** {record['commit']} ({record['commit_date']}, "{short(record['subject'])}"), the last commit outside `tools/bench/`{uncommitted}.
- **Run:** {record['start']} to {record['end']} ({minutes(record['seconds'])}).{rerun_line}
- **Machine:** {m['cpu']}{f" ({m['mhz']} MHz)" if m.get('mhz') else ''}, {m['cores']} cores, {m['memory_gib']:.0f} GiB, {m['kernel']}.
- **Load average** (1, 5, 15 minutes): {fmt_load(record['load_start'])} at the start, {fmt_load(record['load_end'])} at the end; each section gives its own.
- **Build:** {b['build_type']} (CMake's `-O3`, no `-march`; the coverage-mask builders pick AVX2 at run time where the CPU has it), {b['compiler']}; Embree {version('libembree-dev')}, OpenImageIO {version('libopenimageio-dev')}, OpenColorIO {version('libopencolorio-dev')}, TBB {version('libtbb-dev')}, CGAL {version('libcgal-dev')}.

**How to read it.** Counts (tests, candidates, hits, rays) are exact: every run gives the
same. Times are wall clock on a machine whose two cores other work shares: best of N where
a table says so, the settings taking turns run by run so that a busy moment falls on all of
them alike. A ratio of two times of the same run on the same thread count (cone over ray,
approx over exact, one depth over another) is far less sensitive to load than an absolute
time, since both sides meet the same machine, though not immune to it: a figure near its
target under load is worth a quiet rerun. An absolute time moves by ±15% from run to run
here even when the machine is quiet (more below 0.1 s). Two threads over one is the exception:
another process takes a core from a 2-thread run and not from a 1-thread one, so that
ratio measures the code only while the load average stays near what the benchmark's own
threads make (under about 2). Each section gives the load
around it. Each step's raw output is in `out/bench/` (not committed); how
the figures came about is in git's history.
"""


def step_line(doc):
    s = doc["step"]
    return (f"```sh\n{doc['command']}\n# {minutes(s['seconds'])} from {s['start'][11:16]} UTC; load average "
            f"{fmt_load(s['load_start'])} before, {fmt_load(s['load_end'])} after\n```\n")


def pivot(t, row, across, values, row_name=None, short=None):
    """t with one row per value of column `row` and, for each value of column `across`, a
    column per name in `values` (the scripts' tables are long; the report lays them wide)."""
    keys = list(dict.fromkeys(r[row] for r in rows(t)))
    groups = list(dict.fromkeys(r[across] for r in rows(t)))
    fmt = dict(zip(t.names, t.formats))
    wide = Table(t.key, t.title, [(row_name or row, fmt[row])] +
                 [(f"{g} {(short or {}).get(v, v)}", fmt[v]) for g in groups for v in values])
    for k in keys:
        by = {r[across]: r for r in rows(t) if r[row] == k}
        wide.add(k, *[by[g][v] if g in by else None for g in groups for v in values])
    return wide


def split_kernel(t):
    """The kernels table with its "shape, case" column split in two."""
    out = Table(t.key, t.title, [("shape", ""), ("case", "")] + list(zip(t.names[1:], t.formats[1:])))
    for r in t.rows:
        shape, case = r[0].split(", ", 1)
        out.add(shape, case, *r[1:])
    return out


LAYOUTS = {
    "coverage_accuracy": lambda t: pivot(t, "spread a", "shape", ["exact", "approx (the paper's polynomials)"],
                                         short={"approx (the paper's polynomials)": "approx"}),
    "kernels": lambda t: pivot(split_kernel(t), "case", "shape", ["exact M/s", "approx M/s"]),
    "scaling_culling": lambda t: pivot(t, "depth", "culling", ["ns/cone", "cand/cone", "ns/candidate"]),
}


def tables_md(results, step, keys, intros=None):
    doc = results.get(step)
    if not doc:
        return f"*Not measured in this run (step `{step}` failed or was not run).*\n"
    parts = [step_line(doc)]
    for key in keys:
        t = doc["tables"].get(key)
        if t is None:
            continue
        if intros and key in intros:
            parts.append(intros[key])
        parts.append(f"{t.title}:\n\n{LAYOUTS.get(key, lambda t: t)(t).markdown()}\n")
    return "\n".join(parts)


# ---- targets ----

def met(ok):
    return "**yes**" if ok else "**no**"


def targets(results):
    out = []
    acc = rows(table(results, "coverage_accuracy", "coverage_accuracy"))
    if acc:
        worst = max(acc, key=lambda r: r["exact"])
        out.append(("#2", "exact coverage within 1e-6 of an independent oracle",
                    f"worst {worst['exact']:.1e} ({worst['shape']}, {worst['spread a']})", met(worst["exact"] <= 1e-6), None))
    spd = rows(table(results, "spd", "spd"), accel="embree-fatray")
    if spd:
        worst = max(r["cone/ray"] for r in spd)
        repeat = results["spd"]["settings"]["repeat"]
        out.append(("#3", "cone mode / Embree ray mode (1 spp) ≤ 4 on the SPD scenes",
                    f"fat rays, best of {repeat}: {span(spd, 'cone/ray')}", met(worst <= 4), "spd"))
        worst = max(r["cand/touched"] for r in spd)
        out.append(("#3", "culling tightness: candidates per cone / touched per cone ≤ 2",
                    f"fat rays {span(spd, 'cand/touched')}", met(worst <= 2), None))
    for res in (2049, 513):
        flakes = rows(table(results, "scaling", f"scaling_{res}"), accel="embree-fatray")
        if flakes:
            deepest = max(flakes, key=lambda r: r["depth"])
            out.append(("#3", f"time per cone ≤ 3x from 10 to ~600,000 primitives, at {res}x{res}",
                        f"fat rays, {flakes[0]['primitives']:,} to {deepest['primitives']:,} primitives: "
                        f"{deepest['vs depth 1']:.2f}x (smallest spheres {deepest['median px']:.2f} px across)",
                        met(deepest["vs depth 1"] <= 3), "scaling"))
    threads = rows(table(results, "threads", "threads"))
    if threads:
        low = min(threads, key=lambda r: r["speed-up"])
        under = sum(r["speed-up"] < 1.8 for r in threads)
        load = results["threads"]["step"]["load_start"]
        verdict = met(under == 0)
        if under and max(load[0], results["threads"]["step"]["load_end"][0]) > 2:
            verdict += " (loaded machine: not a measure of the code)"
        out.append(("#3", "2 threads over 1 thread ≥ 1.8",
                    f"{low['speed-up']:.2f} ({low['scene']}, {low['mode']}) to "
                    f"{max(r['speed-up'] for r in threads):.2f}; {under} of {len(threads)} rows under 1.8",
                    verdict, "threads"))
    havran = rows(table(results, "spd", "havran"))
    if havran:
        worst = max(havran, key=lambda r: abs(r["difference %"]))
        out.append(("#3", "Havran's `UsedIntPrimRay` within 0.1%",
                    f"worst {worst['difference %']:+.4f}% ({worst['scene']})", met(abs(worst["difference %"]) <= 0.1), None))
    six = rows(table(results, "warnock", "six_spheres"))
    if six:
        ratios = [r["brute / warnock"] for r in six]
        growing = all(b > a for a, b in zip(ratios, ratios[1:]))
        out.append(("#4", "Warnock ≥ 10x fewer tests than brute force per pixel on six_spheres, growing with "
                    "resolution", ", ".join(f"{r['brute / warnock']:.1f}x ({r['res']}²)" for r in six),
                    met(min(ratios) >= 10 and growing), None))
    figure2 = table(results, "shadows", "figure2")
    if figure2:
        e = shadow_bench.equal_error(figure2)
        ok = "ray64_err" in e and e["cone_err"] <= e["ray64_err"] and e["cone_s"] <= 0.1 * e["ray64_s"]
        out.append(("#15", "figure2 at 512²: cone mode reaches ray mode's 64-spp error in ≤ 1/10 of its time",
                    shadow_bench.equal_error_line(e), met(ok), "shadows"))
    teapot = table(results, "shadows", "teapot")
    if teapot:
        ok, line = shadow_bench.teapot_target(teapot)
        out.append(("#15", "diffuse teapot at 512²: relative RMSE ≤ 0.012 at ≤ 1.5x `--shadow ray --hitlist 8`",
                    line, met(ok), "shadows"))
    for key, e in (results.get("secondary") or {}).get("equal_error", {}).items():
        ok, line = secondary_bench.target_line(key.removesuffix("_error"), e)
        out.append(("#16", f"{key.removesuffix('_error')} at 512²: cone mode reaches ray mode's 64-spp error in "
                    "≤ 1/10 of its time", line, met(ok), "secondary"))
    py = python_overhead_target(results)
    if py:
        out.append(("#17", "the package's small jobs ≥ 20x the CLI's rate, overhead < 5 ms per job", py[1], met(py[0]),
                    "python_overhead"))
    sw = sweep_overhead_target(results)
    if sw:
        out.append(("#17", "a sweep's small jobs (1 worker) ≥ 20x the CLI's rate, overhead < 5 ms per job", sw[1],
                    met(sw[0]), "sweep_overhead"))
    pt = peer_target(results)
    if pt:
        out.append(("#18", "equal-error speedup over Mitsuba 3 (10x six_spheres, figure2, figure3; 3x teapot, balls)",
                    pt[1], met(pt[0]), "peer"))
        pr = peer_target(results, over_ray=True)
        out.append(("#18", "equal-error speedup over our ray mode (10x on the same scenes)", pr[1], met(pr[0]), "peer"))
    lines = ["## Targets at a glance", "",
             "Each target of the issues measured here, with this run's figure (computed from the tables below). \"Load\" is "
             "the 1-minute load average before and after the step of a timed figure.", "",
             "| issue | target | measured | met? | load |", "|---|---|---|---|---|"]
    for issue, target, measured, verdict, step in out:
        s = results[step]["step"] if step else None
        load = f"{s['load_start'][0]:.1f} → {s['load_end'][0]:.1f}" if s else "not timed"
        if s and verdict == met(False) and max(s["load_start"][0], s["load_end"][0]) > 2:
            verdict += " (under load: worth a quiet rerun)"
        lines.append(f"| {issue} | {target} | {measured} | {verdict} | {load} |")
    return "\n".join(lines) + "\n"


# ---- sections ----

def coverage_accuracy(results):
    acc = rows(table(results, "coverage_accuracy", "coverage_accuracy"))
    after = ""
    if acc:
        worst = max(acc, key=lambda r: r["exact"])
        approx_column = "approx (the paper's polynomials)"
        approx = max(acc, key=lambda r: r[approx_column])
        after = (f"\nThe exact kernels' worst case ({worst['exact']:.1e}, {worst['shape']}, {worst['spread a']}) is "
                 "double precision's limit on a cap overlap that narrow. `approx`, the paper's planar model, suits "
                 "primary cones (spreads around 1e-3) and is poor for wide ones (up to "
                 f"{approx[approx_column]:.2f} at {approx['spread a']}), which is why `exact` "
                 "is the default.\n")
    return f"""## Coverage accuracy (issue #2)

For 4000 seeded random configurations per shape (spreads log-uniform in [1e-9, 1.4] rad,
distances 1e-4 to 1e7, grazing planes, apex inside spheres), the largest |kernel − oracle|
by spread `a`. The oracle is an independent adaptive quadrature in long double over the
cone's disk of directions (its own error estimate ≤ 1e-13; itself checked against
stratified Monte Carlo and, for spheres, a polar-angle integral:
`tests/unit/core/coverage/test_coverage_oracle.cpp`). Seeded, so every run gives these figures.

{tables_md(results, "coverage_accuracy", ["coverage_accuracy"])}{after}"""


def kernel_ratios(results):
    partial = [r for r in rows(table(results, "kernels", "kernels")) if r["kernel"].endswith(", partial")]
    if not partial:
        return ""
    return ("\nApprox over exact on partial coverage: " +
            ", ".join(f"{r['kernel'].split(',')[0]} {r['approx / exact']:.2f}" for r in partial) +
            (" (below 1, approx is the slower: the exact polygon kernel needs only two `atan2` per fan triangle, "
             "and the clipping to the cone that both share dominates)" if min(r["approx / exact"] for r in partial) < 1
             else "") + ".\n")


def extremes(results):
    after = ""
    spread = rows(table(results, "extremes", "extremes_spread"))
    if spread:
        thin = min(spread, key=lambda r: r["spread a"])
        exact_cols = [c for c in thin if c.endswith(" exact")]
        approx_cols = [c for c in thin if c.endswith(" approx")]
        wide = max(spread, key=lambda r: r["spread a"])
        after = (f"\nThe exact kernels' worst is {max(thin[c] for c in exact_cols):.1e} at a = {thin['spread a']:g} "
                 "(a coordinate's rounding over the spread), the same at every distance; approx reaches "
                 f"{max(wide[c] for c in approx_cols):.2f} at a = {wide['spread a']:g}.\n")
    return f"""## Stability at the extremes (issue 18)

The extremes suite's curves (`tests/extremes`, docs/extremes.md): coverage against the
long-double oracle over spreads 1e-9 .. 1.4 rad and distances 1e-4 .. 1e7 per primitive
kind; shadow cones' visibility across a penumbra against the same oracle, by the light's
spread and the world's scale; Embree's float triangles (`--ray-precision float`) against
the double test at an edge two triangles share. The suite asserts their bounds; it is
seeded, so every run gives these figures. The plot:
`python3 tools/bench/extremes.py --plot docs/extremes/extremes.png`.

{tables_md(results, "extremes", ["extremes_spread", "extremes_distance", "extremes_shadow", "extremes_rayprec"])}{after}"""


def kernels(results):
    return f"""## Coverage kernel throughput (issue #2)

`bench_coverage` over 4096 seeded configurations, spreads log-uniform in [1e-4, 0.3] rad.
"Partial" configurations have 0 < coverage < 1 (the kernels' whole work); "in or out" ones
are wholly inside or outside (early exits). "+ mask" also builds the 64-sample coverage
mask of crack-free compositing; "one spread" gives every cone a 512-pixel image's primary
spread, as in a render, where the mask's sample positions come from a per-thread cache.
In renders the exact/approx difference mostly vanishes (next section): most primary cones
are wholly in or out, and the quick test decides those. Debian's libbenchmark warns
"Library was built as DEBUG": that is the harness, not our Release code.

{tables_md(results, "kernels", ["kernels", "inout"])}{kernel_ratios(results)}"""


def approx_summary(results):
    kernels = rows(table(results, "approx", "approx_kernels"))
    renders = rows(table(results, "approx", "approx_renders"))
    if not kernels or not renders:
        return ""
    mix = [r for r in kernels if r["n"] is None]
    return ("\nOver bench_coverage's mix, approx's speed-up on partial coverage with a mask is " +
            ", ".join(f"{r['kind']} {r['speed-up, partial + mask']:.2f}" for r in mix) +
            " for an error up to " + ", ".join(f"{r['approx worst']:.1e}" for r in mix) +
            f" (the exact kernels': {max(r['exact worst'] for r in mix):.1e} at worst). In the renders approx is "
            f"{span(renders, 'speed-up')} times as fast, at a relative RMSE of "
            f"{span(renders, 'RGB rel RMSE', fmt='{:.1e}')} against exact. By the estimate, exact coverage takes "
            f"at most {span(renders, 'coverage share, high', fmt='{:.0%}')} of primary visibility's time on one "
            "thread: the most that a faster kernel could save there.\n")


def approx(results):
    return f"""## Approx coverage: the speed gained and the error paid (issue 18)

`--coverage approx` (the paper's polynomials) against `exact` (the closed forms), in two
tables. **Kernels:** per primitive kind, the largest |kernel − oracle| by spread band from
test_coverage's 4000 random configurations (the coverage accuracy section's figures; the
test prints the largest per band, no mean), and approx's speed-up over exact in
configurations per second from `bench_coverage`. bench_coverage draws every cone's
spread log-uniform in [1e-4, 0.3] rad and no argument picks a band, so its speed-ups stand
on a row of their own per kind ("bench mix"), beside the worst error of the test's bands
that the mix reaches (a < 0.5; the lowest band reaches down to 1e-6). "In or out" is the
early exit of a cone wholly inside or outside. **Renders:** each scene with default
options but `--coverage`, the best of N runs with exact and approx taking turns (`--stats`
render seconds); the approx image against the exact one: relative RMSE (the RMSE over R,
G, B over the exact image's mean R, G, B), the largest absolute difference over R, G, B,
and alpha alone. Approx also gives the covered part's centroid, where a hit is shaded, so
colour can move where alpha hardly does. "cov/cone" is the coverage evaluations per
primary cone. The counters count evaluations but do not time them, so coverage's share of
primary visibility is an estimate: the primary cones' evaluations (from one-thread
`--no-shadows` runs, best of N beside the others) times the exact kernel's time per
configuration in bench_coverage, over that run's render time. Neither the kind evaluated
nor whether its coverage was partial is counted, so it is a range: "low" takes every
evaluation as an early exit ("in or out") of the cheapest kernel the scene holds; "high"
takes the "sure early exits" (pixels whose count AOVs show one evaluation, one hit and
alpha 1: a cone wholly inside one primitive) as early exits of the dearest kernel and
every other evaluation as a partial one with a mask, at one spread, of the dearest.

{tables_md(results, "approx", ["approx_kernels", "approx_renders"])}{approx_summary(results)}"""


def default_scene(results):
    rs = rows(table(results, "default_scene", "default_scene"))
    after = ""
    if rs:
        overhead = [r["total s (load+build+render+write)"] - r["render s"] for r in rs]
        startup = results["default_scene"].get("startup_s")
        after = (f"\n`--accel auto` (the default) takes brute force here (six primitives). Loading, building and "
                 f"writing the EXR add {min(overhead):.3f} to {max(overhead):.3f} s to the render. Before any of "
                 "that, the process starts: the dynamic loader resolves the ~260 shared libraries that Debian's OIIO "
                 "pulls in" + (f" (`conetrace --help` alone takes {startup:.2f} s, best of 5)" if startup else "") +
                 ".\n")
    return f"""## Default scene: render time, cones per second, peak memory (issue #2)

`scenes/six_spheres.json` at 1024x1024 (1,048,576 primary cones). "Peak MiB" is the
process's peak resident set (`memory.peak_rss_mib`): most of it is what OIIO, OCIO and
Embree map at start-up; the 1024² film with its AOVs is about 36 MiB.

{tables_md(results, "default_scene", ["default_scene"])}{after}"""


def threads(results):
    rs = rows(table(results, "threads", "threads"))
    autogroup = results.get("threads", {}).get("machine", {}).get("sched_autogroup")
    if autogroup is None:  # recorded before machine_facts held it: read by --from-runs on the same machine
        autogroup = machine_facts()["sched_autogroup"]
    after = ""
    if rs:
        for r in rs:
            r["row"] = f"{r['scene']} {r['mode']}"
        after = (f"\nSpeed-ups {span(rs, 'speed-up', name='row')}. Tiles of 16x16 pixels scheduled by TBB; images and counts "
                 "are bit-identical for any thread count (`test_render_determinism`). A row under 1.8 is worth "
                 "rerunning on a quiet machine before it is believed: a 2-thread best 10–30% slower than usual "
                 "beside a normal 1-thread time is a neighbour taking one of the two cores." +
                 (" The kernel's autogroup scheduler (`/proc/sys/kernel/sched_autogroup_enabled` = 1) shares "
                  "the cores between process groups, not threads: while other groups keep both cores busy, "
                  "the benchmark's group gets its share whatever its thread count, so under load the speed-up "
                  "tends to 1." if autogroup else "") + "\n")
    return f"""## Threads: 2 over 1 (issue #3)

Render time on one thread over render time on two, cone mode (fat rays) and ray mode
(Embree `rtcIntersect1`, 1 spp), the 1-thread and 2-thread runs alternating.

{tables_md(results, "threads", ["threads"])}{after}"""


def spd(results):
    fat = rows(table(results, "spd", "spd"), accel="embree-fatray")
    box = rows(table(results, "spd", "spd"), accel="embree-box")
    after = ""
    if fat and box:
        after = (f"\nWith fat rays (what `auto` takes at this resolution) cone over ray is {span(fat, 'cone/ray')} "
                 f"and tightness {span(fat, 'cand/touched')}; the cone BVH's boxes are looser "
                 f"({span(box, 'cand/touched')}). After the in/out test both reach "
                 f"{min(r['kept/touched'] for r in fat + box):.2f}–{max(r['kept/touched'] for r in fat + box):.2f}. "
                 "A cone does inherently more than a ray: it keeps every hit it touches, computes exact coverage "
                 "and a 64-sample mask for each partial hit, shades each visible hit with its own shadow rays, and "
                 "composites. Havran's N_IT counts every ray of a full ray-traced image, ours primary cones only: "
                 "the columns stand beside each other for scale, not against.\n")
    havran_intro = {"havran": "The published invariant for primary rays (`test_spd_invariants` asserts it within "
                              "0.1%), from the ray-mode runs above. Rings and tree tessellate NFF cylinders and cones "
                              "into 16 facets whose mean silhouette width equals the true diameter (rho = r π / "
                              "(N sin(π/N)), `core/scene_io/tessellate.h`), so that counts of hitting rays are unbiased on "
                              "average; teapot's shortfall has no tessellation in it and is the same with "
                              "`--ray-precision float` and `exact`.\n"}
    return f"""## SPD scenes at 513x513: cones against rays, culling tightness (issue #3)

Cone mode with each culling strategy beside Embree ray mode (1 spp, the centre ray) of the
same scene in the same run, all threads; ray mode and each strategy take turns run by run.
Both modes shade with one hard shadow ray per hit and light through Embree (cone mode with
`--shadow ray`; its default shadow cones are measured in their own section below).

- **cand/cone**: primitives culling hands to the quick in/out test per primary cone;
  **cov/cone**: exact coverage evaluations per cone in the default run;
- **touched/cone**: primitives with coverage > 0 per cone, from a run that tests every
  candidate (`--no-occlusion-cull --no-surface-merge`: every facet a cone touches counts);
  **cand/touched** is the issue's tightness, **kept/touched** the same after the in/out test;
- **cone/ray**: cone-mode render time over ray-mode render time, the issue's target;
- **ray tests/ray**: ray mode's exact primitive tests per ray, primary and shadow (those
  Embree's BVH traversal asks of our primitives), beside
  **N_IT**: Havran's published intersection tests per ray, the best grid and the best
  octree of all his configurations (`../shared/spd/havran_stats_*.txt`);
- **build s**, **accel B/prim**: the accelerator's build time and memory per primitive
  (Embree's memory monitor plus our arrays): the cone BVH, the ray scene and, for fat rays,
  the fat-ray scene.

{tables_md(results, "spd", ["spd", "havran"], havran_intro)}{after}"""


def culling(results):
    return f"""## Culling alone (issue #3)

`bench_culling`: every primary cone of a 513x513 image once through the culling stage
only, one thread, over the cone's whole depth (renders cull depth first, hence the SPD
table's lower candidate counts). Packets are the axis rays of 8 neighbouring pixels as one
`rtcOccluded8`, as renders send them.

{tables_md(results, "culling", ["culling"])}"""


def scaling(results):
    after = []
    for res in (513, 2049):
        rs = rows(table(results, "scaling", f"scaling_{res}"), accel="embree-fatray")
        if rs:
            d1, dn = rs[0], max(rs, key=lambda r: r["depth"])
            after.append(f"at {res}² {dn['vs depth 1']:.2f}x ({dn['cand/cone']:.2f} candidates and "
                         f"{dn['hits/cone']:.2f} hits per cone at depth {dn['depth']}, against {d1['cand/cone']:.2f} "
                         f"and {d1['hits/cone']:.2f} at depth 1)")
    summary = f"\nTime per cone with fat rays from depth 1 to the deepest flake: {'; '.join(after)}.\n" if after else ""
    cull = rows(table(results, "scaling", "scaling_culling"))
    if cull:
        growth = []
        for strategy in dict.fromkeys(r["culling"] for r in cull):
            rs = [r for r in cull if r["culling"] == strategy]
            d1, dn = rs[0], max(rs, key=lambda r: r["depth"])
            growth.append(f"{strategy} {dn['ns/candidate vs depth 1']:.2f}x per candidate and "
                          f"{dn['ns/cone vs depth 1']:.2f}x per cone")
        summary += f"Culling alone, depth {dn['depth']} over depth 1: {'; '.join(growth)}.\n"
    return f"""## Scaling with primitive count: sphereflakes (issue #3)

Sphereflakes of depth 1 to 6 (SPD's balls recursion, 10 to 597,871 spheres plus SPD's floor
polygon, made by `tools/sphereflake`), cone mode, the default view, all threads, at 513x513
and 2049x2049. "median px" is the median sphere's diameter in pixels (nine in ten of a
flake's spheres are its smallest). At 2049² the deepest flake's smallest spheres are about a
pixel across and the ratio measures the accelerator's growth with the count; at 513² they
are a third of a pixel, each cone holds several, and the ratio measures the scene's density
per pixel as much (meeting 3x there needs level of detail, a later stage). "us/hit" is the
time per cone over the hits per cone; the culling table separates per-cone from
per-candidate cost.

{tables_md(results, "scaling", ["scaling_513", "scaling_2049", "scaling_culling"])}{summary}"""


def accuracy(results):
    rs = rows(table(results, "accuracy", "accuracy"))
    after = {8: [], 64: []}
    for scene in dict.fromkeys(r["scene"] for r in rs):
        by = {r["options"]: r["RGB mean abs err"] for r in rs if r["scene"] == scene}
        for k, merged, facets in ((8, "(default)", "--no-surface-merge"),
                                  (64, "--hitlist 64", "--no-surface-merge --hitlist 64")):
            if merged in by and facets in by:
                after[k].append(f"{scene} {by[merged]:.4f} merged against {by[facets]:.4f} facet by facet")
    summary = "".join(f"\nMean RGB error at K = {k}: {'; '.join(v)}." for k, v in after.items() if v)
    summary += "\n" if summary else ""
    return f"""## Image error against an area-sampled reference

Cone mode against Embree ray mode at 256 rays per pixel spread over each pixel's cone
footprint (the same filter as the cone's coverage), on the two scenes of NFF cylinders: as
is (the facets of one cylinder that face the eye the same way merge into one hit), facet by
facet (`--no-surface-merge`), and with a hit list of 64 instead of 8 ("K overflows" counts
the cones that had more hits than their list holds).

{tables_md(results, "accuracy", ["accuracy"])}{summary}"""


def warnock_time(r):
    faster = r["warnock(embree) s"] < r["embree s"]
    return (f"At {r['res']}² Warnock over an Embree root took {r['warnock(embree) s']:.3f} s against "
            f"{r['embree s']:.3f} s per pixel (single runs)" +
            (": empty blocks skip their pixels' cones altogether." if faster else "."))


def warnock(results):
    six = rows(table(results, "warnock", "six_spheres"))
    after = ""
    if six:
        after = ("\nCoherence alone removes " + ", ".join(f"{100 * r['removed vs brute']:.1f}%" for r in six) +
                 " of brute force's tests at " + ", ".join(f"{r['res']}²" for r in six) +
                 " (the paper's order of magnitude). Against per-pixel fat rays, which hand each pixel little more "
                 "than what its cone touches, per-pixel tests over Warnock's are " +
                 ", ".join(f"{r['embree / warnock']:.2f}" for r in six) + " (below 1 Warnock does more: a pixel tests "
                 "its whole block's list). " + warnock_time(six[-1]) + "\n")
    intros = {
        "spd_129": "\nEvery SPD scene, shadows off (the paper's Warnock case counts primary visibility only, and "
                   "brute-force shadow rays would dominate the brute-force times). At 129² few pixels share a "
                   "block's tests and every level of the recursion re-tests its parent's list.\n",
        "min_block": "\nSmaller blocks move tests from the pixels to the block level; a mesh's triangles are small "
                     "against a large block, so a large leaf block hands each pixel a long list.\n"}
    return f"""## Warnock screen subdivision: what image coherence removes (issue #4)

"Tests" are every quick in/out test plus every exact coverage evaluation of the run, block
level included. Two comparisons: **coherence alone** (the paper's setting), brute force per
pixel against the Warnock driver over a brute-force root, both testing every candidate
(`--no-occlusion-cull`); and **against the best per-pixel culling**, Embree fat rays per
pixel against the Warnock driver over an Embree root, both with their defaults. "Removed"
is 1 − Warnock tests / baseline tests (negative: Warnock did more). Images and hit lists
are identical to the per-pixel path's (`test_warnock`). Default `--warnock-min-block 4`.
Times are single runs; the counts are exact.

{tables_md(results, "warnock", ["six_spheres", "spd_129", "min_block"], intros)}{after}
SPD scenes at 513x513 (brute force per pixel takes minutes here):

{tables_md(results, "warnock_513", ["spd_513"])}
The SPD tables run with shadows off, and six_spheres' lights cast none: Warnock's
coherence covers primary cones only; for secondary cones it is still to come.
"""


def driver(results):
    rs = rows(table(results, "driver", "driver"))
    summary = ""
    if rs:
        warnock = [r for r in rs if r["chosen"] == "warnock"]
        pixel = [r for r in rs if r["chosen"] == "pixel"]
        worst = max(rs, key=lambda r: r["auto / best"])
        parts = []
        if warnock:
            parts.append(f"auto took Warnock in {len(warnock)} rows (list ratio "
                         f"{min(r['list ratio'] for r in warnock):.2f} to {max(r['list ratio'] for r in warnock):.2f}; "
                         f"Warnock / pixel {min(r['warnock / pixel'] for r in warnock):.2f} to "
                         f"{max(r['warnock / pixel'] for r in warnock):.2f})")
        if pixel:
            parts.append(f"per pixel in {len(pixel)} (list ratio {min(r['list ratio'] for r in pixel):.2f} to "
                         f"{max(r['list ratio'] for r in pixel):.2f}; Warnock / pixel "
                         f"{min(r['warnock / pixel'] for r in pixel):.2f} to "
                         f"{max(r['warnock / pixel'] for r in pixel):.2f})")
        summary = (f"\n{'; '.join(parts)}. Auto over the faster of the two at worst "
                   f"{worst['auto / best']:.2f} ({worst['scene']} at {worst['res']}², its estimate included: "
                   f"{worst['estimate s']:.4f} s). Single rows within about 10% of 1 are noise on this machine.\n")
    return f"""## Driver: per pixel or Warnock, chosen by `--driver auto` (issue 18)

The default `--driver auto` (`shading/driver_choice.h`) renders cone mode through Warnock's
screen subdivision where, on a sample of at most 1,024 pixels, the leaf blocks' lists are no
longer than what per-pixel culling hands a pixel ("list ratio" at most 1), and per pixel
otherwise; both give the same image. "auto s" includes the estimate ("estimate s"). Default
options otherwise: shadow cones, whose share of the time is the same under both drivers.

{tables_md(results, "driver", ["driver"])}{summary}"""


def shadows(results):
    figure2 = table(results, "shadows", "figure2")
    teapot = table(results, "shadows", "teapot")
    after = ""
    if figure2:
        e = shadow_bench.equal_error(figure2)
        met_64 = "ray64_err" in e and e["cone_err"] <= e["ray64_err"] and e["cone_s"] <= 0.1 * e["ray64_s"]
        after += (f"\n**Target** (cone mode reaches the error that ray mode needs 64 spp for, in at most a tenth of "
                  f"ray mode's time at that spp): {met(met_64)}. "
                  f"{shadow_bench.equal_error_line(e)}\n")
    if teapot:
        ok, line = shadow_bench.teapot_target(teapot)
        after += f"\n**Target** (relative RMSE ≤ 0.012 at ≤ 1.5x the time of `--shadow ray --hitlist 8`, the issue's today): {met(ok)}. {line}\n"
    counts_intro = {"shadow_counts": """
Per scene: shadow cones per primary cone (by_kind.shadow.cones, matched re-traces included),
candidates culling hands each shadow cone, the fractions of shadow cones that were clear (no
occluder: empty culls included) and empty culls, the cones traced again from the matched
start disk, and the cost of one shadow cone and of one shadow ray: the render time less the
`--no-shadows` time over the cones traced (cone mode) or the shadow rays traced (`--shadow
ray`); "-" where nothing was traced or the difference is below the timing noise.
"""}
    return f"""## Shadow cones (issue 15)

Cone mode traces one shadow cone per hit and light, from the hit's footprint to the light's
disk (fuzzy and anti-aliased); `--shadow ray` traces `--shadow-rays` rays from each hit's
representative point, and ray mode as many from each of its rays' hits, stratified over
the light. "rel RMSE" is the RMSE over R, G, B (`conetrace compare`) over the reference's
mean R, G, B; "mean abs err" the mean absolute difference over R, G, B. References are
cached in `out/bench/shadow_refs/` by a hash of the scene, the binary and the settings.

{tables_md(results, "shadows", ["figure2", "teapot", "shadow_counts"], counts_intro)}{after}"""


def secondary(results):
    doc = results.get("secondary")
    if not doc:
        return ""
    after = ""
    for key, e in doc["equal_error"].items():
        ok, line = secondary_bench.target_line(key.removesuffix("_error"), e)
        after += f"\n**Target** (cone mode reaches the error ray mode needs 64 spp for, in at most a tenth of its time): {met(ok)}. {line}\n"
    counts_intro = {"secondary_counts": """
Per scene: reflected and refracted cones per primary cone, candidates culling hands each,
the converging beams (traced up to their focus as parallel beams, then as the cone past it),
hits whose secondary cones the budget of 512 per primary cone stopped, and the cost of one
secondary cone: the render time less the `--bounces 0` time over the secondary cones traced
(the shadow cones of their hits included).
"""}
    return f"""## Reflected and refracted cones (issue 16)

Mirrors and glass with `--bounces` (0 by default): each secondary cone carries the spread
and virtual origin the surface's curvature gives it (Coddington's equations), widened by a
dull reflection's spread; ray mode follows one ray per reflection or refraction. The rows
"bounces 0" are cone mode without secondary cones, what they add. Errors as in the shadow
section, against ray mode at many rays.

{tables_md(results, "secondary", ["figure3_error", "glass_error", "secondary_counts"], counts_intro)}{after}"""


PYTHON_WAY = "Python: render (scene loaded once)"


def python_overhead_target(results):
    """(met, figure) of issue 17's target, from the package's way of running many small jobs."""
    r = rows(table(results, "python_overhead", "python_overhead"), way=PYTHON_WAY)
    if not r:
        return None
    r = r[0]
    return (r["x CLI"] >= 20 and r["overhead ms/job"] < 5,
            f"{r['x CLI']:.0f}x the CLI's jobs per second, {r['overhead ms/job']:.2f} ms overhead per job")


def python_overhead(results):
    after = ""
    target = python_overhead_target(results)
    if target:
        after = (f"\n**Target** (at least 20 times the CLI's jobs per second, under 5 ms of overhead per job "
                 f"beyond its render time; \"{PYTHON_WAY}\"): {met(target[0])}. {target[1]}.\n")
    return f"""## The Python package's overhead per job (issue 17)

Small jobs, six_spheres at 64x64, one after the other: as CLI processes (`conetrace render
... -o JOB.exr --stats JOB.json -q`, each paying the process start and the libraries' load)
and in one Python process through the package (`conetrace.load`, `Scene.render`,
`Image.write`). "render ms/job" is the stats' `time.render_s`; "overhead ms/job" the wall
time per job less it.

{tables_md(results, "python_overhead", ["python_overhead"])}{after}"""


SWEEP_WAY = "sweep, local, 1 worker"


def sweep_overhead_target(results):
    """(met, figure) of issue 17's target for a sweep on one worker: its overhead is the
    wall time per job less the render's."""
    r = rows(table(results, "sweep_overhead", "sweep_overhead"), way=SWEEP_WAY)
    if not r:
        return None
    r = r[0]
    overhead = r["wall ms/job"] - r["render ms/job"]
    return (r["x CLI"] >= 20 and overhead < 5,
            f"{r['x CLI']:.1f}x the CLI's jobs per second, {overhead:.2f} ms overhead per job "
            f"({r['worker ms/job']:.2f} ms of it in the worker)")


def sweep_overhead(results):
    after = ""
    target = sweep_overhead_target(results)
    if target:
        after = (f"\n**Target** (at least 20 times the CLI's jobs per second, under 5 ms of overhead per job "
                 f"beyond its render time; \"{SWEEP_WAY}\"): {met(target[0])}. {target[1]}.\n")
    return f"""## A sweep's overhead per job (issue 17)

The same small jobs through `python -m conetrace.sweep` (docs/sweeps.md), each its own row
in the sweep's SQLite database: the local backend with 1 and 2 worker processes, and a Dask
LocalCluster of 2. "wall ms/job" is the run's wall time per job (planning, starting the
workers, every row written); "worker ms/job" a job's time in its worker beyond its render;
"start s" the LocalCluster's start, outside the wall time. The sweep's jobs write no image
(the spec names none); the CLI's each write an EXR, as a CLI job must write something.

{tables_md(results, "sweep_overhead", ["sweep_overhead"])}{after}"""


def batch_frames(results):
    return f"""## Batch rendering: frames per second on a camera path (issue 17)

A 64-frame orbit around six_spheres at 512x512 (frame 0 is the scene's own view), each
frame written as an EXR (every channel, zip): in one process, frame after frame (camera
set, render, write), with OpenEXR's own threads off and on; as a batch
(`conetrace.batch.render_frames`: the accelerator built once, each image written on a
writer thread while the next frame renders); and as a sweep whose spec has the orbit as
its `frames` (docs/sweeps.md), on the local backend with 1 and 2 workers and on a Dask
LocalCluster of 2. "write ms" is a frame's mean write (on the writer thread in a batch and
a sweep), "write share" what the write adds to a frame's wall time beyond its render in
one process (a sweep's wall time holds its workers' start too: ~1 s for the local backend's).

{tables_md(results, "batch_frames", ["batch_frames"])}"""
# Issue 18's targets of the equal-error speedup over Mitsuba 3, per scene; over our ray mode
# it is 10x on each.
PEER_TARGETS = {"six_spheres": 10, "figure2": 10, "figure3": 10, "teapot": 3, "balls": 3}


def peer_target(results, over_ray=False):
    """(met, figure) of issue 18's speedup over Mitsuba 3 (over our ray mode) on the scenes
    measured. A bound ("<=": the other renderer is below cone mode's error at its fewest
    spp) never meets it."""
    r = rows(table(results, "peer", "peer_equal_error"))
    r = [x for x in r if x["scene"] in PEER_TARGETS]
    if not r:
        return None
    col, goal = ("over ray mode", lambda x: 10) if over_ray else ("speedup", lambda x: PEER_TARGETS[x["scene"]])
    bound = lambda x: ("ray mode <=" in x["note"]) if over_ray else x["note"].startswith("<=")
    ok = all(x[col] is not None and x[col] >= goal(x) and not bound(x) for x in r)
    return ok, "; ".join(f"{x['scene']} " + ("-" if x[col] is None else f"{x[col]:.1f}x") + f" (target {goal(x)}x)"
                         for x in r)


def peer(results, record):
    step = record["steps"].get("peer", {})
    if step.get("skipped"):
        return f"""## Against a peer: Mitsuba 3 (issue 18)

*Skipped in this run: {step['skipped']}.* Its last measurement is in the README's table
and `docs/peer/`, each with its command and the commit it measured.
"""
    after = ""
    target = peer_target(results)
    if target:
        ray = peer_target(results, over_ray=True)
        after = (f"\n**Target** (equal-error speedup of cone mode over Mitsuba 3: at least 10x on six_spheres, "
                 f"figure2 and figure3, 3x on the SPD teapot and balls): {met(target[0])}. {target[1]}. "
                 f"Over our ray mode (10x on each): {met(ray[0])}. {ray[1]}.\n")
    return f"""## Against a peer: Mitsuba 3 (issue 18)

Each scene made diffuse (no highlight, mirror or glass; black background; every light
casting shadows; figure3's mirror balls keep their mirrors, one reflection followed: ours
`--bounces 1`, Mitsuba's path integrator at max_depth 3), rendered by conetrace (cone mode
with default options; ray mode) and by Mitsuba 3 from `tools/bench/mitsuba_peer.py`'s
translation (direct integrator, emitter samples only, path on figure3, each light alone
and the images summed, so that it pays no light-selection noise), each against its own
converged render; render time only, Mitsuba's after a warm-up
render at the same spp (its JIT compile excluded). "speedup" is Mitsuba's time at cone
mode's error, interpolated in log-log, over cone mode's time; "<=" where Mitsuba is below
cone mode's error at its fewest spp (its time there is a bound).

{tables_md(results, "peer", ["peer_equal_error", "peer_curves"])}{after}
![Error against time per scene: Mitsuba 3, our ray mode and cone mode](docs/peer/equal_error.png)
"""


MEASURED_ONCE = """## Measured once

Not repeated by `run_all.sh`; kept because the README or the code cites them. Each names
the commit it measured and its command.

**`--accel auto`'s choice** (`choose_accel` in `accel/accel.cpp`, cf6f39d). Render time of
`conetrace render SCENE --res NxN --threads 1 --accel embree-box` over the same with
`--accel embree-fatray`, best of 3, on 3197383 (B4 and B6 are `tools/sphereflake 4` and `6`):

| scene | 33x33 | 65x65 | 129x129 | 257x257 |
|---|---|---|---|---|
| balls | 1.26 | 1.40 | 1.50 | 1.62 |
| gears | 0.95 | 1.02 | 1.11 | 1.17 |
| mount | 0.81 | 1.02 | 1.33 | 1.64 |
| rings | 0.94 | 1.05 | 1.32 | 1.59 |
| teapot | 0.98 | 1.14 | 1.34 | 1.54 |
| tetra | 0.75 | 0.84 | 0.93 | 1.16 |
| tree | 0.69 | 0.80 | 0.89 | 1.01 |
| B4 (7,381 spheres) | 1.25 | 1.40 | 1.51 | 1.60 |
| B6 | 1.00 | 1.03 | 1.12 | 1.32 |

Below 1 the cone BVH is faster: thumbnails of mesh scenes, whose cones are wider than most
polygons, so that every prism is mostly fat and the axis crosses dozens. `auto` takes the
cone BVH when most primitives are polygons and their median fattening (the cone's radius
at a polygon over the polygon's bounding radius) exceeds 1.5: tetra, mount and gears at
33x33, tree up to 257x257. It errs towards fat rays: tetra at 65x65 and 129x129 and rings
at 33x33 would be 1.06–1.19x faster with the cone BVH.

**A million polygons** (5c2b0d4, single runs, 2 threads, beside a test suite on the same
cores): tree with `--cylinder-segments 256` (1,048,321 facets and 4,095 spheres) at 513x513,
`conetrace render ../shared/spd/tree.nff --cylinder-segments 256 --res 513x513 --accel A --stats S.json`.
Fat rays take 502 bytes per primitive (the stats JSON's `accel.memory_bytes`) and peak at
1,148 MiB; the cone BVH alone takes 157 bytes and peaks at 573 MiB. Fat rays build in
5.6 s against 1.5 s and render in 8.1 s against 9.6 s: the facets are sub-pixel, so the
prisms save little (59 candidates per cone against 92). Hence the README's advice of
`--accel embree-box` for meshes of many millions of polygons.
"""


def report(record, results):
    parts = [header(record), targets(results), coverage_accuracy(results), extremes(results), kernels(results),
             approx(results), default_scene(results), threads(results), spd(results), culling(results), scaling(results), accuracy(results),
             warnock(results), driver(results), shadows(results), secondary(results), python_overhead(results),
             sweep_overhead(results), batch_frames(results), peer(results, record), MEASURED_ONCE]
    return "\n".join(p.rstrip("\n") + "\n" for p in parts)

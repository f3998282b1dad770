#!/usr/bin/env python3
"""The tables of docs/physics.md, computed from what tiltops writes.

    python3 scripts/physics_tables.py TABLE OUT

reads the run folders and files scripts/physics-tables.sh made under OUT/runs/ and writes
OUT/TABLE.md (a markdown table). Every number docs/physics.md quotes from a run is one of
these; the tables go into the document verbatim between <!-- table:TABLE --> and
<!-- /table --> (scripts/physics-tables.sh --update writes them, --check compares them).
"""
import json
import math
import os
import re
import sys

DAY = 86400.0


def fmt(x, digits):
    """x with `digits` decimals and thousands separators; −0 printed as 0."""
    s = f"{x:,.{digits}f}"
    if re.fullmatch(r"-0(\.0*)?", s):
        s = s[1:]
    return s.replace("-", "−")


def deg(x):
    """An angle in degrees: 4 decimals, or 2 significant digits below 0.001°."""
    return (fmt(x, 4) if abs(x) >= 1e-3 or x == 0.0 else f"{x:.1e}") + "°"


def pct(x, digits=1):
    return fmt(100.0 * x, digits) + " %"


def table(header, rows):
    out = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    out += ["| " + " | ".join(str(c) for c in r) + " |" for r in rows]
    return "\n".join(out) + "\n"


class Telemetry:
    """The columns asked for of a telemetry.csv, as floats, row by row."""

    def __init__(self, path, columns):
        self.columns = ["t_s"] + [c for c in columns if c != "t_s"]
        self.data = {c: [] for c in self.columns}
        with open(path) as f:
            header = f.readline().rstrip("\n").split(",")
            idx = []
            for c in self.columns:
                if c not in header:
                    sys.exit(f"{path}: no column {c}")
                idx.append(header.index(c))
            lists = [self.data[c] for c in self.columns]
            for line in f:
                v = line.split(",")
                for lst, i in zip(lists, idx):
                    lst.append(float(v[i]))
        self.t = self.data["t_s"]

    def window(self, t0, t1, *cols):
        """Rows with t0 < t <= t1 (t0 None: from the start), as lists per column."""
        keep = [k for k, t in enumerate(self.t) if (t0 is None or t > t0) and t <= t1]
        return [[self.data[c][k] for k in keep] for c in cols]


def rms(xs):
    return math.sqrt(sum(x * x for x in xs) / len(xs))


def maxabs(xs):
    return max(abs(x) for x in xs)


def summary(out, run):
    with open(os.path.join(out, "runs", run, "summary.json")) as f:
        return json.load(f)


def run_path(out, run, name="telemetry.csv"):
    return os.path.join(out, "runs", run, name)


def settled_after(t, xs, bound):
    """The first time after which |x| stays below bound (the last frame above it)."""
    last = 0.0
    for ti, x in zip(t, xs):
        if abs(x) >= bound:
            last = ti
    return last


# ---------------------------------------------------------------------------------------
# Constants that follow from the scenario's inputs (no run).

OMEGA0 = 7.292115e-5  # rad/s, the orbit-frame rate (the Earth's)


def scenario_values(src, names):
    """name = expression pairs of procedures/scenarios/koreasat_i2.lua (numbers and IN_LBF),
    comments left out; a name "R.x" is x inside the file's `R = { ... }`."""
    with open(os.path.join(src, "procedures", "scenarios", "koreasat_i2.lua")) as f:
        full = re.sub(r"--[^\n]*", "", f.read())
    v = {}
    for name in names:
        text, n = full, name
        if "." in name:
            block, n = name.split(".")
            text = re.search(r"\b" + block + r"\s*=\s*\{[^}]*\}", full).group(0)
        m = re.search(r"\b" + n + r"\s*=\s*([-0-9.e* ]+(?:IN_LBF[ *]*)*)[,}\n]", text)
        if not m:
            sys.exit(f"procedures/scenarios/koreasat_i2.lua: no {n} = <number>")
        v[name] = eval(m.group(1), {"__builtins__": {}}, {"IN_LBF": 0.112984829})
    return v


def t_constants(out):
    src = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    v = scenario_values(src, ["Ix", "Iy", "Iz", "h_nominal_Nms", "dipole_Am2", "skew_deg", "field_Bz_nT", "R.h_Nms2"])
    ix, iy, iz, h = v["Ix"], v["Iy"], v["Iz"], v["h_nominal_Nms"]
    hg = (-ix - iy + iz) * OMEGA0 + h
    sigma = hg / math.sqrt(ix * iy)
    mb = v["dipole_Am2"] * v["field_Bz_nT"] * 1e-9
    tx = mb * math.cos(math.radians(v["skew_deg"]))
    rh = v["R.h_Nms2"]
    return table(["from the scenario's inputs (`koreasat_i2.lua`)", "value"], [
        ["h (475 in·lbf·s)", fmt(h, 2) + " N·m·s"],
        ["h_g = (−Ix − Iy + Iz) ω0 + h", fmt(hg, 2) + " N·m·s"],
        ["nutation period 2π √(Ix Iy)/h_g (Eq. 14)", fmt(2 * math.pi / sigma, 1) + " s"],
        ["torquer torque M·Bz; its yaw part T_x = M cos β·Bz", f"{mb:.1e} N·m; {tx:.2e} N·m"],
        ["yaw offset T_x/(h ω0) of a torquer held on", fmt(math.degrees(tx / (h * OMEGA0)), 2) + "°"],
        ["2° of h", fmt(math.radians(2.0) * h, 1) + " N·m·s"],
        ["R_h = 0.1 (in·lbf·s)²; its σ", f"{rh:.2e} (N·m·s)²; " + fmt(math.sqrt(rh), 3) + " N·m·s"],
    ])


# ---------------------------------------------------------------------------------------
# The paper's figures (4 days, last 24 h) and the EKF of Fig. 8.

def t_figures(out):
    rows = []
    for run, label in (("fig5", "`paper_fig5` (truth, no torquer)"),
                       ("fig9", "`paper_fig9` (estimate, all axes)"),
                       ("fig9_eq32", "`paper_fig9_eq32` (Eq. 32 as printed)"),
                       ("fig9_lead0", "`paper_fig9`, `lead_s = 0` (Eq. 37 exactly)")):
        s = summary(out, run)["tracking"]
        rows.append([label, fmt(s["pitch"]["rms_deg"], 4) + "°", fmt(s["roll"]["max_deg"], 3) + "°",
                     fmt(s["yaw"]["max_deg"], 3) + "° / " + fmt(s["yaw"]["rms_deg"], 3) + "°"])
    return table(["run (4 days, last 24 h)", "pitch error RMS", "roll error max", "yaw error max / RMS"], rows)


def t_fig8(out):
    s = summary(out, "fig8")["ekf_error"]
    tel = Telemetry(run_path(out, "fig8"), ["roll_ekf_err_deg", "pitch_ekf_err_deg"])
    t, r, p = tel.window(None, 7200.0, "t_s", "roll_ekf_err_deg", "pitch_ekf_err_deg")
    first = next(ti for ti, x, y in zip(t, r, p) if abs(x) < 0.003 and abs(y) < 0.003)
    rows = [["roll and pitch error first below 0.003° / below it from then on",
             fmt(first, 0) + " s / " + fmt(max(settled_after(t, r, 0.003), settled_after(t, p, 0.003)), 0) + " s"]]
    for key, label in (("t_30min", "30 min"), ("t_1h", "1 h"), ("t_2h", "2 h")):
        e = s[key]
        rows.append([f"yaw error / σ at {label}",
                     fmt(abs(e["yaw_deg"]), 3) + "° / " + fmt(e["yaw_sigma_deg"], 3) + "°"])
    return table(["`paper_fig8` (EKF, first 2 h)", "measured"], rows)


# ---------------------------------------------------------------------------------------
# Eq. 8, the reference's signs, the pivot swing.

def t_eq8(out):
    with open(os.path.join(out, "runs", "reference.csv")) as f:
        header = f.readline().strip().split(",")
        first = dict(zip(header, map(float, f.readline().split(","))))
    tn = first["t_node_s"]
    printed = (23.05 + 200.94) / 360.0 * DAY
    return table(["Eq. 8 on the paper's elements", "value"], [
        ["t = (ω + ν)/ω0 at the epoch (`tiltops reference`, `t_node_s`)",
         fmt(tn, 0) + " s = " + fmt(tn / DAY, 4) + " day"],
        ["the paper's 0.622 day from ν = 200.94°, ω0 = 360°/86,400 s",
         fmt(printed, 1) + " s = " + fmt(printed / DAY, 4) + " day"],
    ])


def t_reference(out):
    with open(os.path.join(out, "runs", "reference.csv")) as f:
        header = f.readline().strip().split(",")
        rows = [dict(zip(header, map(float, line.split(",")))) for line in f]
    d = {ax: max(abs(r[f"{ax}_ref_deg"] - r[f"{ax}_ref_geo_deg"]) for r in rows)
         for ax in ("roll", "pitch", "yaw")}
    pitch = max(abs(r["pitch_ref_deg"]) for r in rows)
    return table(["paper's reference − exact geometric reference (2 days, 1-min steps)", "max"], [
        ["roll", f"{d['roll']:.1e}°"],
        ["yaw", f"{d['yaw']:.1e}°"],
        ["pitch", fmt(d["pitch"], 4) + "° (the pitch reference itself: " + fmt(pitch, 4) + "°)"],
    ])


def t_pivot(out):
    s = summary(out, "fig9")["pivot"]
    with open(os.path.join(out, "runs", "forecast.csv")) as f:
        header = f.readline().strip().split(",")
        first = dict(zip(header, f.readline().strip().split(",")))
    return table(["pivot swing at i = 2°", "value"], [
        ["needed, ±(1 + re/(a − re))·i (`tiltops forecast`, day 0)", "±" + fmt(float(first["pivot_analytic_deg"]), 2) + "°"],
        ["flown, `paper_fig9` 4 days", fmt(s["min_deg"], 2) + "° / +" + fmt(s["max_deg"], 2) + "°"],
    ])


# ---------------------------------------------------------------------------------------
# The default scenario: yaw settling, the torquer's first days, Seoul's stations.

def t_settling(out):
    tel = Telemetry(run_path(out, "default"), ["yaw_err_deg", "torquer"])
    t, y, q = tel.window(None, 4 * DAY, "t_s", "yaw_err_deg", "torquer")
    s = summary(out, "default")["tracking"]["yaw"]
    first30 = [abs(x) for ti, x in zip(t, q) if ti <= 30 * 3600.0]
    last_on = max((ti for ti, x in zip(t, q) if x != 0.0), default=0.0)
    return table(["`koreasat_i2`, 4 days", "measured"], [
        ["yaw error below 0.4° from", fmt(settled_after(t, y, 0.4) / 3600.0, 1) + " h"],
        ["yaw error below 0.2° from", fmt(settled_after(t, y, 0.2) / 3600.0, 1) + " h"],
        ["yaw error max / RMS, day 4", fmt(s["max_deg"], 3) + "° / " + fmt(s["rms_deg"], 3) + "°"],
        ["torquer on, first 30 h", pct(sum(first30) / len(first30), 0)],
        ["torquer last on", fmt(last_on / DAY, 2) + " day"],
    ])


def t_seoul(out):
    cols = [f"seoul_1m2_{c}" for c in ("az_deg", "el_deg", "loss_dB")] + ["seoul_4m5_loss_dB", "seoul_9m_loss_dB"]
    tel = Telemetry(run_path(out, "default"), cols)
    az, el, l12, l45, l9 = tel.window(DAY, 2 * DAY, *cols)
    st = summary(out, "default")["service"]["stations"]
    n = len(l12)
    return table(["Seoul (37.5° N 127.0° E), `koreasat_i2` day 2", "measured"], [
        ["azimuth", fmt(min(az), 2) + "–" + fmt(max(az), 2) + "°"],
        ["elevation", fmt(min(el), 2) + "–" + fmt(max(el), 2) + "°"],
        ["fixed 1.2-m dish: loss max", fmt(max(l12), 1) + " dB"],
        ["fixed 1.2-m dish: beyond 3 dB / beyond 1 dB", pct(sum(1 for x in l12 if x > 3.0) / n, 0) + " / " +
         pct(sum(1 for x in l12 if x > 1.0) / n, 0) + " of the day"],
        ["program-tracking 9-m dish: loss max", f"{max(l9):.1g} dB"],
        ["step-tracking 4.5-m dish: loss max", fmt(max(l45), 2) + " dB (" +
         fmt(st["seoul_4m5"]["repeaks"], 0) + " re-peaks in 4 days)"],
    ])


# ---------------------------------------------------------------------------------------
# The filter outside the paper's environment.

CHI2_3_3SIGMA = 14.156  # χ²₃ quantile at 99.73 % (the 3σ probability): P(NIS > it) = 0.27 %


def consistency(out, run, t0, t1):
    axes = ("roll", "pitch", "yaw")
    cols = ["nis"] + [f"{a}_ekf_err_deg" for a in axes] + [f"{a}_sigma_deg" for a in axes]
    tel = Telemetry(run_path(out, run), cols)
    w = dict(zip(cols, tel.window(t0, t1, *cols)))
    n = len(w["nis"])
    res = {"n": n, "nis": sum(w["nis"]) / n, "nis_out": sum(1 for x in w["nis"] if x > CHI2_3_3SIGMA)}
    anyout = [False] * n
    for a in axes:
        e, s = w[f"{a}_ekf_err_deg"], w[f"{a}_sigma_deg"]
        out_a = [abs(x) > 3.0 * sg for x, sg in zip(e, s)]
        anyout = [p or q for p, q in zip(anyout, out_a)]
        res[a] = (rms(e), sum(s) / n, sum(out_a))
    res["any"] = sum(anyout)
    return res


def t_disturbed(out):
    rows = []
    for run, label, t0, t1 in (("disturbed_paperQ", "the paper's Q, 12–24 h", DAY / 2, DAY),
                               ("disturbed", "the scenario's Q, 12–24 h", DAY / 2, DAY),
                               ("disturbed", "the scenario's Q, 24–48 h", DAY, 2 * DAY)):
        c = consistency(out, run, t0, t1)
        row = [label, fmt(c["nis"], 2) + " / " + pct(c["nis_out"] / c["n"], 2)]
        for a in ("roll", "pitch", "yaw"):
            e, s, _ = c[a]
            row.append(deg(e) + " / " + deg(s))
        row.append(" / ".join(fmt(c[a][2], 0) for a in ("roll", "pitch", "yaw")) +
                   " of " + fmt(c["n"], 0) + " (" + pct(c["any"] / c["n"], 2) + ")")
        rows.append(row)
    return table(["`koreasat_i2_disturbed`", "mean NIS / NIS > 14.16", "roll error RMS / mean σ", "pitch", "yaw",
                  "frames outside 3σ: roll / pitch / yaw"], rows)


# ---------------------------------------------------------------------------------------
# What the customer on the ground sees.

def t_service(out):
    cols = ["beam_error_km", "pol_error_deg", "eirp_loss_dB"]
    tel = Telemetry(run_path(out, "fig9"), cols)
    be, pol, eirp = tel.window(2 * DAY, 3 * DAY, *cols)
    (pol5,) = Telemetry(run_path(out, "fig5"), ["pol_error_deg"]).window(2 * DAY, 3 * DAY, "pol_error_deg")
    return table(["day 3 (truth)", "measured"], [
        ["`paper_fig9` beam error RMS / max", fmt(rms(be), 1) + " km / " + fmt(max(be), 1) + " km"],
        ["`paper_fig9` polarization error RMS / max", fmt(rms(pol), 3) + "° / " + fmt(maxabs(pol), 3) + "°"],
        ["`paper_fig9` EIRP loss max (3° beam)", fmt(max(eirp), 3) + " dB"],
        ["`paper_fig5` polarization error RMS / max", fmt(rms(pol5), 2) + "° / " + fmt(maxabs(pol5), 2) + "°"],
    ])


def t_ephemeris(out):
    v = {}
    with open(os.path.join(out, "runs", "i11.txt")) as f:
        for line in f:
            m = re.match(r"(LM0|LM1|LATC1|LATS1)\s+(\S+)", line)
            if m:
                v[m.group(1)] = float(m.group(2))
            m = re.match(r"WORST_RESIDUAL\s+lon (\S+) deg\s+lat (\S+) deg", line)
            if m:
                v["res_lon"], v["res_lat"] = float(m.group(1)), float(m.group(2))
    return table(["`tiltops ephemeris --format i11 --days 7`", "value"], [
        ["LM0 (mean longitude at epoch)", fmt(v["LM0"], 5) + "° E"],
        ["LM1 (two-body drift; × 365 days)", fmt(v["LM1"], 5) + "°/day (" + fmt(v["LM1"] * 365.0, 1) + "° a year)"],
        ["LATC1 / LATS1", f"{v['LATC1']:.0e} / {v['LATS1']:.0e} °/day"],
        ["worst residual: longitude / latitude", fmt(v["res_lon"], 5) + "° / " + fmt(v["res_lat"], 4) + "°"],
    ])


def t_forecast(out):
    with open(os.path.join(out, "runs", "forecast.txt")) as f:
        text = f.read()
    k = re.search(r"k = re/\(a - re\) = (\S+)", text).group(1)
    mn = re.search(r"minimum inclination (\S+) deg on (\S+)", text)
    tri = re.search(r"triaxiality drift (\S+) deg/day\^2, east-west dV (\S+) m/s per year", text)
    inf = re.search(r"plan infeasible from (\S+) \(day \d+, [^)]*\): i = (\S+) deg", text)
    with open(os.path.join(out, "runs", "forecast.csv")) as f:
        header = f.readline().strip().split(",")
        rows = [dict(zip(header, line.strip().split(","))) for line in f]
    limit = float(rows[0]["pivot_limit_deg"])
    kk = float(k)
    j2000 = next((r["utc"][:10] for r in rows if (1 + kk) * float(r["i_j2000_deg"]) > limit), "never")
    return table(["`tiltops forecast --years 10` (default scenario)", "value"], [
        ["k = re/(a − re)", k],
        ["minimum inclination", mn.group(1) + "° on " + mn.group(2)],
        ["±(1 + k)·i beyond the ±" + fmt(limit, 0) + "° travel", (inf.group(1) + ", i = " + inf.group(2) + "°") if inf else "never"],
        ["the same with i to the J2000 equator", j2000],
        ["triaxiality at the slot; east–west ΔV", tri.group(1).replace("-", "−") + "°/day²; " + tri.group(2) + " m/s a year"],
    ])


def t_orbit_error(out):
    def fit(run):
        tel = Telemetry(run_path(out, run), ["t_node_s", "yaw_err_deg", "roll_err_deg"])
        tn, y, r = tel.window(3 * DAY, 4 * DAY, "t_node_s", "yaw_err_deg", "roll_err_deg")
        u = [7.2921150e-5 * x for x in tn]
        return lstsq3(u, y)[1], lstsq3(u, r)[2]

    yb, rb = fit("default")
    ye, re_ = fit("orbit_error")
    return table(["`koreasat_orbit_error` − `koreasat_i2`, day 4, fit on [1, cos u, sin u]", "value"], [
        ["yaw error", fmt(ye - yb, 4) + "° cos u"],
        ["roll error", fmt(re_ - rb, 4) + "° sin u"],
    ])


def lstsq3(u, y):
    """Least squares of y on [1, cos u, sin u] (normal equations, Gaussian elimination)."""
    basis = [[1.0, math.cos(x), math.sin(x)] for x in u]
    a = [[sum(b[i] * b[j] for b in basis) for j in range(3)] for i in range(3)]
    v = [sum(b[i] * yy for b, yy in zip(basis, y)) for i in range(3)]
    for c in range(3):
        piv = max(range(c, 3), key=lambda r: abs(a[r][c]))
        a[c], a[piv], v[c], v[piv] = a[piv], a[c], v[piv], v[c]
        for r in range(c + 1, 3):
            f = a[r][c] / a[c][c]
            a[r] = [x - f * z for x, z in zip(a[r], a[c])]
            v[r] -= f * v[c]
    x = [0.0] * 3
    for c in (2, 1, 0):
        x[c] = (v[c] - sum(a[c][j] * x[j] for j in range(c + 1, 3))) / a[c][c]
    return x


# ---------------------------------------------------------------------------------------
# Long: the torquer sweep, 60 days and a year on the secular orbit.

SWEEP = [0.05, 0.10, 0.15, 0.20, 0.25, 0.30, 0.40, 0.50]


def t_torquer_sweep(out):
    rows, roll = [], []
    for th in SWEEP:
        row = [fmt(th, 2) + "°"]
        for law in ("paper", "momentum"):
            run = f"sweep_{law}_{th:.2f}"
            s = summary(out, run)
            (q,) = Telemetry(run_path(out, run), ["torquer"]).window(3 * DAY, 4 * DAY, "torquer")
            row += [fmt(s["tracking"]["yaw"]["max_deg"], 3) + "°",
                    pct(sum(abs(x) for x in q) / len(q), 0) + " / " + pct(s["torquer"]["duty"], 1)]
            roll.append(s["tracking"]["roll"]["max_deg"])
        rows.append(row)
    t = table(["threshold", "Eq. 32 yaw max", "Eq. 32 duty day 4 / 4 days", "momentum yaw max",
               "momentum duty day 4 / 4 days"], rows)
    return t + "\nRoll max over day 4: " + fmt(min(roll), 3) + "–" + fmt(max(roll), 3) + "° over every case.\n"


def t_secular60(out):
    d = summary(out, "secular60")["orbit"]["days"]
    return table(["`koreasat_secular`, 60 days", "day 0", "day 60"], [
        ["inclination of date", fmt(d[0][2], 3) + "°", fmt(d[-1][2], 3) + "°"],
        ["node", fmt(d[0][3], 2) + "°", fmt(d[-1][3], 2) + "°"],
    ])


def t_year(out):
    s = summary(out, "year")
    est = s["service"]["estimate"]
    folder = os.path.join(out, "runs", "year")
    mb = lambda n: fmt(os.path.getsize(os.path.join(folder, n)) / 1e6, 0) + " MB"
    ops = s["operations"]
    return table(["daily plan, `koreasat_secular`, 1 year, `--telemetry-every 10m`", "measured"], [
        ["verdict; checks failed", s["verdict"] + "; " + fmt(s["checks"]["failed"], 0) + " of " +
         fmt(s["checks"]["passed"] + s["checks"]["failed"], 0)],
        ["red / yellow alarms; commands failed verification",
         f"{ops['red_alarms']} / {ops['yellow_alarms']}; {ops['commands_failed_verification']}"],
        ["inclination of date", fmt(s["orbit"]["i_start_deg"], 3) + "° → " + fmt(s["orbit"]["i_end_deg"], 3) + "°"],
        ["beam error max / EIRP loss max (estimate, from day " + fmt(s["service"]["window_start_s"] / DAY + 1, 0) + " on)",
         fmt(est["beam_error_km"]["max"], 0) + " km / " + fmt(est["eirp_loss_dB"]["max"], 3) + " dB"],
        ["commands", fmt(s["commands"]["total"] / 1e6, 2) + " M"],
        ["`telemetry.csv` / `commands.csv` / `session.db`",
         mb("telemetry.csv") + " / " + mb("commands.csv") + " / " + mb("session.db")],
    ])


def t_year_perf(out):
    p = summary(out, "year")["performance"]
    return table(["the same run, this machine (not compared by --check)", "measured"], [
        ["wall time; speed", fmt(p["wall_s"], 0) + " s; " + fmt(p["speed_factor"], 0) + "× real time"],
        ["peak RSS", fmt(p["peak_rss_MB"], 0) + " MB"],
    ])


TABLES = {name[2:]: f for name, f in globals().items() if name.startswith("t_") and callable(f)}

def blocks(doc):
    """{name: text} of the <!-- table:NAME --> ... <!-- /table --> blocks of a document."""
    found = {}
    for m in re.finditer(r"<!-- table:(\w+) -->\n(.*?)<!-- /table -->", doc, re.S):
        found[m.group(1)] = m.group(2)
    return found


def doc_mode(mode, doc_path, out, names):
    """--check: each table against the document's block; --update: write them into it."""
    with open(doc_path) as f:
        doc = f.read()
    have = blocks(doc)
    bad = 0
    for name in names:
        with open(os.path.join(out, name + ".md")) as f:
            text = f.read()
        if name not in have:
            print(f"{doc_path}: no block <!-- table:{name} --> ... <!-- /table -->")
            bad += 1
        elif have[name] != text:
            if mode == "--check":
                import difflib
                print(f"{doc_path}: table {name} differs from what the program measures:")
                sys.stdout.writelines(difflib.unified_diff(have[name].splitlines(True), text.splitlines(True),
                                                           "docs", "measured"))
                bad += 1
            else:
                doc = doc.replace(f"<!-- table:{name} -->\n{have[name]}<!-- /table -->",
                                  f"<!-- table:{name} -->\n{text}<!-- /table -->")
                print(f"{doc_path}: table {name} updated")
    if mode == "--update":
        with open(doc_path, "w") as f:
            f.write(doc)
    return bad


if __name__ == "__main__":
    if len(sys.argv) >= 4 and sys.argv[1] in ("--check", "--update"):
        sys.exit(1 if doc_mode(sys.argv[1], sys.argv[2], sys.argv[3], sys.argv[4:]) else 0)
    if len(sys.argv) != 3 or sys.argv[1] not in TABLES:
        sys.exit("usage: physics_tables.py TABLE OUT; TABLE: " + ", ".join(sorted(TABLES)))
    text = TABLES[sys.argv[1]](sys.argv[2])
    with open(os.path.join(sys.argv[2], sys.argv[1] + ".md"), "w") as f:
        f.write(text)

#!/usr/bin/env python3
"""The report of a densus reproduction: OUTDIR/report.md and OUTDIR/report.html.

    make_report.py --indir INDIR --outdir OUTDIR [--figure-seconds S] FIGURE...

Called by figures/make_figures.sh after the figures are drawn and every input is checked.
It shows at a glance whether the reproduction holds: a verdict line; the paper's constants
beside ours with errors and the difference in units of the combined error (and, when
INDIR/small_K/ holds densus_fit --max-K tables, the same at small K); the collapse test;
the other fits; every figure with its caption; the tier, wall-clock time, commit and date
(INDIR/meta.tsv); and the inputs it was made from. The paper's values below are the only
place outside figures/paper_reference.gp where they appear, as the reference to compare with.
Standard library only.
"""
import argparse
import html
import math
import os
import sys

# Trulsson, Andreotti & Claudin, PRL 109, 118305 (2012): value, error, as printed.
PAPER = [
    ("alpha", "α", 0.635, 0.009),
    ("phi_c", "φ_c", 0.8139, 0.0003),
    ("b", "b", 0.412, 0.006),
    ("mu_c", "μ_c", 0.277, 0.001),
    ("mu_F", "μ_F", 0.85, 0.01),
    ("sqrt_K0", "√K₀", 0.29, 0.01),
]
PREDICTED_EXPONENT = 2.0  # f_tau, f_p ~ (phi_c - phi)^-2, a consequence of Eq. 6

CAPTIONS = {
    "fig1": "Fig. 1. Fractions of the dissipated power (contacts, drag plus Archimedes, "
            "lubrication, fluid) against I/J at fixed φ, log x; solid: fits c_i J/(J + αI²); "
            "dashed: 1 minus their sum. Insets: μ against I/J with its mean; the set-up drawn "
            "from an engine configuration, with the fluid profile u_f(y).",
    "fig2": "Fig. 2. μ against φ for each I/J family (μ_p = 0.4); solid: Eq. 8 with the "
            "global fit's constants; dashed: φ_c and μ_c; dotted grey: the paper's fit. "
            "Inset: the same for frictionless grains (μ_p = 0).",
    "fig3a": "Fig. 3a. φ against K = J + αI², log x; solid: Eq. 6; dashed: φ_c. "
             "Inset: φ against J alone.",
    "fig3b": "Fig. 3b. μ against K, log x; solid: Eq. 7; dashed: μ_c and μ_F. "
             "Inset: μ against I² alone.",
    "fig3c": "Fig. 3c. f_τ = μ/K against φ, log y; solid: Eqs. 6–7; dashed: φ_c. "
             "Inset: f_p = 1/K.",
    "speed_error": "Speed against error: |systematic error| of μ and φ (bars: statistical "
                   "error) against the wall-clock time of one point, one curve per knob.",
}


def read_table(path):
    """(comments, header, rows as dicts) of a tab-separated table with # comments."""
    comments, header, rows = [], None, []
    with open(path) as f:
        for line in f:
            line = line.rstrip("\r\n")
            if line.lstrip().startswith("#"):
                comments.append(line.lstrip()[1:].strip())
                continue
            if not line.strip():
                continue
            fields = [x.strip() for x in line.split("\t")]
            if header is None:
                header = fields
            else:
                rows.append(dict(zip(header, fields)))
    return comments, header or [], rows


def named_values(path):
    """name -> (value, stderr) of a densus_fit name/value[/stderr] table."""
    out = {}
    for r in read_table(path)[2]:
        try:
            out[r["name"]] = (float(r["value"]), float(r.get("stderr", "0") or 0))
        except (KeyError, ValueError):
            pass
    return out


def read_meta(path):
    meta = {}
    with open(path) as f:
        for line in f:
            s = line.strip()
            if not s or s.startswith("#"):
                continue
            parts = s.split(None, 1)
            if len(parts) == 2 and parts[0] != "key":
                meta[parts[0]] = parts[1].strip()
    return meta


def pm(v, e):
    """v ± e: e to one significant digit (two when it starts with 1 or 2), v alike."""
    if not (e > 0) or not math.isfinite(e):
        return f"{v:.4g}"
    exponent = int(math.floor(math.log10(e)))
    leading = int(e / 10.0**exponent + 1e-9)
    digits = max(0, (1 if leading < 3 else 0) - exponent)
    return f"{v:.{digits}f} ± {e:.{digits}f}"


def g(v, n=3):
    if v is None or not math.isfinite(v):
        return "–"
    return "0" if v == 0 else f"{v:.{n}g}"


def mark(z):
    a = abs(z)
    return "✓" if a <= 2 else ("~" if a <= 3 else "✗")


def duration(seconds):
    s = int(round(seconds))
    if s < 120:
        return f"{s} s"
    h, m = divmod(s // 60, 60)
    return f"{s} s ({h} h {m:02d} min)" if h else f"{s} s ({m} min)"


class Doc:
    """A few block types rendered to Markdown and to HTML."""

    def __init__(self):
        self.blocks = []

    def h(self, level, text):
        self.blocks.append(("h", level, text))

    def p(self, text, bold_prefix=""):
        self.blocks.append(("p", bold_prefix, text))

    def banner(self, text):
        self.blocks.append(("banner", text))

    def table(self, header, rows):
        self.blocks.append(("table", header, rows))

    def figure(self, name, caption):
        self.blocks.append(("figure", name, caption))

    def markdown(self):
        out = []
        for b in self.blocks:
            if b[0] == "h":
                out.append("#" * b[1] + " " + b[2])
            elif b[0] == "p":
                out.append((f"**{b[1]}** " if b[1] else "") + b[2])
            elif b[0] == "banner":
                out.append(f"> **{b[1]}**")
            elif b[0] == "table":
                out.append("| " + " | ".join(b[1]) + " |")
                out.append("|" + "---|" * len(b[1]))
                for r in b[2]:
                    out.append("| " + " | ".join(str(c).replace("|", "\\|") for c in r) + " |")
            elif b[0] == "figure":
                out.append(f"![{b[1]}]({b[1]}.png)\n\n{b[2]} [PDF]({b[1]}.pdf)")
            out.append("")
        return "\n".join(out)

    def html(self, title):
        e = html.escape
        out = ["<!DOCTYPE html>", "<html><head><meta charset=\"utf-8\">",
               f"<title>{e(title)}</title>",
               "<style>body{font-family:sans-serif;max-width:60em;margin:auto;padding:1em}"
               "table{border-collapse:collapse}td,th{border:1px solid #bbb;padding:.2em .6em}"
               "th{background:#eee}.banner{background:#fde8e8;border:2px solid #c0392b;"
               "padding:.6em;font-weight:bold}img{max-width:100%}figure{margin:1em 0}</style>",
               "</head><body>"]
        for b in self.blocks:
            if b[0] == "h":
                out.append(f"<h{b[1]}>{e(b[2])}</h{b[1]}>")
            elif b[0] == "p":
                out.append("<p>" + (f"<b>{e(b[1])}</b> " if b[1] else "") + e(b[2]) + "</p>")
            elif b[0] == "banner":
                out.append(f"<p class=\"banner\">{e(b[1])}</p>")
            elif b[0] == "table":
                out.append("<table><tr>" + "".join(f"<th>{e(c)}</th>" for c in b[1]) + "</tr>")
                for r in b[2]:
                    out.append("<tr>" + "".join(f"<td>{e(str(c))}</td>" for c in r) + "</tr>")
                out.append("</table>")
            elif b[0] == "figure":
                out.append(f"<figure><img src=\"{e(b[1])}.png\" alt=\"{e(b[1])}\">"
                           f"<figcaption>{e(b[2])} <a href=\"{e(b[1])}.pdf\">PDF</a>"
                           "</figcaption></figure>")
        out.append("</body></html>")
        return "\n".join(out)


def against_paper(const):
    """Table rows of the six constants beside the paper's, and their differences in combined
    standard errors."""
    rows, zs = [], []
    for key, sym, pv, pe in PAPER:
        v, e = const[key]
        z = (v - pv) / math.hypot(e, pe)
        zs.append(z)
        rows.append([sym, pm(pv, pe), pm(v, e), f"{z:+.1f}", mark(z)])
    return rows, zs


def main(argv):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--indir", required=True)
    ap.add_argument("--outdir", required=True)
    ap.add_argument("--figure-seconds", type=float, default=None)
    ap.add_argument("figures", nargs="*")
    a = ap.parse_args(argv[1:])
    ind = lambda name: os.path.join(a.indir, name)

    meta = read_meta(ind("meta.tsv"))
    const = named_values(ind("constants.tsv"))
    coll_comments, _, coll_rows = read_table(ind("collapse.tsv"))
    coll = {r["name"]: float(r["value"]) for r in coll_rows if "value" in r}
    fam_rows = read_table(ind("collapse_families.tsv"))[2]

    # Inputs actually read, and whether any is marked synthetic.
    inputs = sorted(f for f in os.listdir(a.indir) if f.endswith(".tsv"))
    synthetic = meta.get("tier", "").lower() == "synthetic"
    provenance = []
    for f in inputs:
        comments, _, rows = read_table(ind(f))
        if any("SYNTHETIC" in c for c in comments):
            synthetic = True
        provenance.append([f, len(rows), comments[0] if comments else ""])

    # Constants against the paper.
    crow, zs = against_paper(const)
    n_ok = sum(abs(z) <= 2 for z in zs)
    collapse_pass = coll.get("pass", 0) == 1
    holds = n_ok == len(PAPER) and collapse_pass

    d = Doc()
    title = "densus: reproduction of Trulsson, Andreotti & Claudin, PRL 109, 118305 (2012)"
    d.h(1, title)
    if synthetic:
        d.banner("SYNTHETIC INPUTS: these tables are test data made from arbitrary constants, "
                 "not simulation results. Nothing below says anything about the physics.")
    done, total = meta.get("points_finished", ""), meta.get("points_total", "")
    failed = meta.get("points_failed", "0")
    if done.isdigit() and total.isdigit() and int(done) < int(total):
        d.banner(f"PARTIAL TIER: {done} of {total} points finished, {failed} failed (see the "
                 "campaigns' manifest.tsv and run logs); the fits and figures hold the finished "
                 "ones only.")
    d.p(f"{'HOLDS' if holds else 'DOES NOT HOLD'}: {n_ok} of {len(PAPER)} constants within "
        f"2 combined standard errors of the paper; collapse in K: "
        f"{'PASS' if collapse_pass else 'FAIL'}.", "Verdict:")
    fig_s = f"; figures drawn in {duration(a.figure_seconds)}" \
        if a.figure_seconds is not None else ""
    def seconds(key):
        v = meta.get(key, "")
        return duration(float(v)) if v.replace(".", "", 1).isdigit() else v or "?"
    d.table(["tier", "wall-clock", "the runs' own clocks (core time)", "commit", "date"],
            [[meta.get("tier", "?"), seconds("wall_seconds"), seconds("run_core_seconds"),
              meta.get("commit", "?"), meta.get("date", "?")]])
    d.p(f"Figures: {', '.join(a.figures) or 'none'}{fig_s}.")

    d.h(2, "Constants of Eqs. 6–7 (global fit, K = J + αI²)")
    d.table(["constant", "paper", "densus", "(densus − paper) / combined error", ""], crow)
    d.p("✓ within 2, ~ within 3, ✗ beyond 3 combined standard errors "
        "(√(σ_densus² + σ_paper²)). The paper's errors are as printed.")
    diag = [(k, const.get(k, (math.nan, 0))[0]) for k in
            ("chi2_red", "dof", "n_points", "covariance_scale")]
    d.p(", ".join(f"{k} = {g(v, 4)}" for k, v in diag) + ".", "Fit quality:")

    small = ind(os.path.join("small_K", "constants.tsv"))
    if os.path.exists(small) and os.path.exists(ind(os.path.join("small_K", "collapse.tsv"))):
        s_comments = read_table(small)[0]
        s_const = named_values(small)
        s_coll = {r["name"]: float(r["value"]) for r in
                  read_table(ind(os.path.join("small_K", "collapse.tsv")))[2] if "value" in r}
        d.h(2, "The same fit at small K only (densus_fit --max-K)")
        srow = against_paper(s_const)[0]
        d.table(["constant", "paper", "densus, small K", "(densus − paper) / combined error",
                 ""], srow)
        settled = next((c for c in s_comments if "range has settled" in c), "")
        d.p(f"{settled}; χ²_red = {g(s_const.get('chi2_red', (math.nan,))[0])}, "
            f"spread between families χ²_red = {g(s_coll.get('spread_chi2_red'))}, collapse "
            f"{'PASS' if s_coll.get('pass', 0) == 1 else 'FAIL'}. Eqs. 6-7 generalise small-I and "
            "small-J laws; the verdict above fits every point (campaigns/VISCOUS_BRANCH.md). "
            "μ_F and √K₀, the large-K end of Eq. 7, are barely constrained here.",
            "Range:")

    d.h(2, "Collapse in K")
    verdict = next((c for c in coll_comments if c.startswith(("PASS", "FAIL"))), None)
    if verdict:
        d.p(verdict)
    d.table(["statistic", "value", "criterion"], [
        ["spread between families at equal K, χ²_red", g(coll.get("spread_chi2_red")),
         f"≤ {g(coll.get('max_spread_chi2_red'))}"],
        ["χ²_red against K", g(coll.get("chi2_red_K")), f"≤ {g(coll.get('max_chi2_red'))}"],
        ["χ²_red against J alone", g(coll.get("chi2_red_J_only")), ""],
        ["χ²_red against I alone", g(coll.get("chi2_red_I_only")), ""],
        ["χ²_red(K) / min(J alone, I alone)",
         g(coll["chi2_red_K"] / min(coll["chi2_red_J_only"], coll["chi2_red_I_only"])),
         f"≤ {g(coll.get('max_ratio_to_alternatives'))}"],
        ["I/J families", g(coll.get("n_families")), ""],
        ["α of Eq. 6 (φ) alone ± stderr, χ²_red",
         f"{g(coll.get('alpha_phi_only'))} ± {g(coll.get('alpha_phi_only_err'))}, "
         f"{g(coll.get('chi2_red_phi_only'))}", "(not a criterion)"],
        ["α of Eq. 7 (μ) alone ± stderr, χ²_red",
         f"{g(coll.get('alpha_mu_only'))} ± {g(coll.get('alpha_mu_only_err'))}, "
         f"{g(coll.get('chi2_red_mu_only'))}", "(not a criterion)"],
        ["α_τ/α_P of Eqs. 6-7 with two α (1: the paper's one) ± stderr, χ²_red",
         f"{g(coll.get('alpha_tau_over_P'))} ± {g(coll.get('alpha_tau_over_P_err'))}, "
         f"{g(coll.get('chi2_red_two_alphas'))}", "(not a criterion)"],
    ])
    if fam_rows:
        d.table(["I/J", "points", "rms residual φ", "rms residual μ", "mean residual φ",
                 "mean residual μ", "offset φ", "offset μ"],
                [[r["I_over_J"], r["n"], g(float(r["rms_phi"])), g(float(r["rms_mu"])),
                  g(float(r["mean_phi"])), g(float(r["mean_mu"])),
                  g(float(r["offset_phi"])), g(float(r["offset_mu"]))] for r in fam_rows])
        d.p("Residuals (model − data) in units of each point's standard error; offsets: the "
            "family's mean of data − fit, in units of φ and μ.")

    d.h(2, "Other fits")
    rows = []
    if "eq8_mu_c" in const:
        pb = 0.412 * 0.29
        pbe = math.hypot(0.412 * 0.01, 0.29 * 0.006)
        for key, sym, pv, pe in (("eq8_mu_c", "μ_c", 0.277, 0.001),
                                 ("eq8_mu_F", "μ_F", 0.85, 0.01),
                                 ("eq8_b_sqrt_K0", "b√K₀", pb, pbe)):
            if key in const:
                v, e = const[key]
                z = (v - pv) / math.hypot(e, pe)
                rows.append([f"Eq. 8 direct, {sym}", pm(pv, pe), pm(v, e), f"{z:+.1f}", mark(z)])
    for key, sym in (("f_tau_n", "f_τ exponent n"), ("f_p_n", "f_p exponent n")):
        if key in const:
            v, e = const[key]
            z = (v - PREDICTED_EXPONENT) / e if e > 0 else math.nan
            rows.append([sym, "2 (predicted)", pm(v, e), f"{z:+.1f}", mark(z) if e > 0 else ""])
    if rows:
        d.table(["quantity", "paper", "densus", "difference / error", ""], rows)
    if "fig1" in a.figures and os.path.exists(ind("dissipation.tsv")):
        diss = named_values(ind("dissipation.tsv"))
        drow = []
        for name, label in (("frac_drag", "drag + Archimedes"), ("frac_lubrication",
                                                                  "lubrication"),
                            ("frac_fluid", "fluid")):
            if name + "_c" in diss:
                v, e = diss[name + "_c"]
                chi = diss.get(name + "_chi2_red", (math.nan, 0))[0]
                drow.append([label, pm(v, e), g(chi)])
        if drow:
            d.p("Fig. 1, fits c_i J/(J + αI²) of the dissipation fractions (α of the global fit "
                "unless the table says free):")
            d.table(["fraction", "c_i", "χ²_red"], drow)

    # The Fig. 2 inset shows only the frictionless points that do not depend on e (the SM's
    # rule; densus_e_independent decides from the runs at both restitutions).
    pairs = ind("e_pairs.tsv")
    if os.path.exists(pairs):
        prow = [[r.get("I_over_J", "?"), r.get("inertial_number", "?"),
                 r.get("restitutions", "?"), g(float(r.get("min_contacts", "nan")), 3),
                 r.get("verdict", "?")] for r in read_table(pairs)[2]]
        kept = [r for r in prow if r[4] == "independent"]
        d.p(f"Fig. 2 inset, μ_p = 0: {len(kept)} of {len(prow)} points do not depend on e and "
            "are shown (both restitutions of each; the SM finds them roughly those with two or "
            "more contacts a grain):")
        d.table(["I/J", "I", "e", "contacts a grain (fewest)", "verdict"],
                kept + [r for r in prow if r[4] != "independent"])

    d.h(2, "Figures")
    for f in a.figures:
        d.figure(f, CAPTIONS.get(f, f))

    d.h(2, "Inputs")
    d.p(f"From {os.path.abspath(a.indir)}:")
    d.table(["table", "data rows", "first comment"], provenance)

    with open(os.path.join(a.outdir, "report.md"), "w") as f:
        f.write(d.markdown())
    with open(os.path.join(a.outdir, "report.html"), "w") as f:
        f.write(d.html(title))


if __name__ == "__main__":
    main(sys.argv)

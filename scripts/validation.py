#!/usr/bin/python3
"""Regenerates the numbers and plots of docs/validation.md.

    python3 scripts/validation.py [--bin BUILD/thesis_validation] (--write | --check) [--no-plots]

Runs the `thesis_validation` program (apps/thesis_validation/main.cpp: every run goes
through stepsynth's Simulate()), then
  --write  replaces the block between <!-- validation:begin --> and
           <!-- validation:end --> in docs/validation.md and redraws the plots
           docs/validation_<robot>.svg (theta(t), delta(t), both models);
  --check  exits 1 if any number in the document's block differs from the
           recomputed one by more than 1 in its last printed digit (the same
           check as tests/apps/thesis_validation_test.cpp).
Needs /usr/bin/python3 with python3-matplotlib for the plots only.
"""
import argparse, csv, os, re, subprocess, sys, tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
DOC = os.path.join(ROOT, "docs", "validation.md")
BEGIN, END = "<!-- validation:begin -->\n", "<!-- validation:end -->"


def find_binary(given):
    if given:
        return given
    for d in ("build-thesis", "build", "build-cli"):
        p = os.path.join(ROOT, d, "thesis_validation")
        if os.path.exists(p):
            return p
    sys.exit("thesis_validation not found: build it (cmake --build <dir> --target thesis_validation) or pass --bin")


def block_of(text):
    i, j = text.find(BEGIN), text.find(END)
    if i < 0 or j < 0:
        sys.exit("docs/validation.md has no validation:begin/end block")
    return i + len(BEGIN), j


NUM = re.compile(r"^[-+]?[0-9]*\.?[0-9]+$")


def drift(doc, now):
    a, b = doc.split(), now.split()
    if len(a) != len(b):
        return ["the tables changed shape (%d vs %d tokens)" % (len(a), len(b))]
    out = []
    for x, y in zip(a, b):
        if x == y:
            continue
        if not (NUM.match(x) and NUM.match(y)):
            out.append("document '%s' vs now '%s'" % (x, y))
            continue
        ulp = 10.0 ** -(len(x) - x.index(".") - 1) if "." in x else 1.0
        if abs(float(x) - float(y)) > max(1e-6 * abs(float(x)), 1.01 * ulp):
            out.append("document %s vs now %s" % (x, y))
    return out


def plot(csv_dir):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    runs = [("thesis_euler", "thesis model, Euler 1 ms (Appendix B program)", "-"),
            ("thesis_cvode", "thesis model, CVODE (converged)", "--"),
            ("rigid_cvode", "rigid model, CVODE", "-")]
    for robot in ("thesis_final", "thesis_prelim"):
        fig, (ax1, ax2) = plt.subplots(2, 1, figsize=(8, 6.5), sharex=True)
        for name, label, style in runs:
            path = os.path.join(csv_dir, "%s_%s.csv" % (robot, name))
            with open(path) as f:
                rows = list(csv.DictReader(f))
            t = [float(r["t"]) for r in rows]
            ax1.plot(t, [float(r["theta_deg"]) for r in rows], style, label=label)
            ax2.plot(t, [float(r["delta_mm"]) for r in rows], style, label=label)
        ax1.set_ylabel("theta [deg]")
        ax2.set_ylabel("delta [mm] (> 0: slider back)")
        ax2.set_xlabel("t [s]")
        ax1.set_title("%s: theta(t) and delta(t) under both models" % robot)
        ax1.grid(True, alpha=0.3)
        ax2.grid(True, alpha=0.3)
        ax1.legend(fontsize=8)
        fig.tight_layout()
        out = os.path.join(ROOT, "docs", "validation_%s.svg" % robot)
        fig.savefig(out, metadata={"Date": None})
        plt.close(fig)
        print("wrote", os.path.relpath(out, ROOT))


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--bin")
    g = ap.add_mutually_exclusive_group(required=True)
    g.add_argument("--write", action="store_true")
    g.add_argument("--check", action="store_true")
    ap.add_argument("--no-plots", action="store_true")
    args = ap.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        now = subprocess.run([find_binary(args.bin), "--examples", os.path.join(ROOT, "examples"), "--csv", tmp],
                             check=True, capture_output=True, text=True).stdout
        with open(DOC) as f:
            text = f.read()
        i, j = block_of(text)
        if args.check:
            bad = drift(text[i:j], now)
            for b in bad[:20]:
                print("drift:", b)
            if bad:
                print("docs/validation.md is out of date: python3 scripts/validation.py --write")
                return 1
            print("docs/validation.md matches the recomputed tables")
            return 0
        with open(DOC, "w") as f:
            f.write(text[:i] + now + text[j:])
        print("updated docs/validation.md")
        if not args.no_plots:
            plot(tmp)
    return 0


if __name__ == "__main__":
    sys.exit(main())

"""Plot of build/bin/BenchEigenSolvers' tables: each eigen-solver's error against the relative gap
of the near-degenerate pair, next to its time per tensor (docs/eigen-solver-accuracy.md).

    build/bin/BenchEigenSolvers | python3 Testing/Benchmarks/eigen_solver_plot.py out.png

Reads the Markdown tables the benchmark prints on standard input: "Time per decomposition" and
the near-degenerate families (b1) prolate and (b2) oblate, whose column "pair vs exact max" is
the solver's own error (against the exact eigenvectors of the rounded input). The line eps / g is
what a backward-stable solver reaches.
"""
import re
import sys
import time

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

SOLVERS = ("Iterative", "ClosedForm (guarded)", "raw compute()", "raw computeDirect()")
EPS = 2.220446049250313e-16


def sections(text):
    """{heading: [rows as lists of cells]} of the Markdown tables under each ### heading."""
    found, heading = {}, None
    for line in text.splitlines():
        if line.startswith("### "):
            heading = line[4:]
            found[heading] = []
        elif heading and line.startswith("|") and not line.startswith("|---"):
            found[heading].append([c.strip() for c in line.strip("|").split("|")])
    return found


def near_degenerate(rows):
    """{solver: ([g], [pair vs exact max])} from a (b1) / (b2) table."""
    header = rows[0]
    column = header.index("pair vs exact max")
    curves = {s: ([], []) for s in SOLVERS}
    for row in rows[1:]:
        if row[1] in curves:
            curves[row[1]][0].append(float(row[0]))
            curves[row[1]][1].append(float(row[column]))
    return curves


def main():
    text = sys.stdin.read()
    tables = sections(text)
    timing = next(rows for name, rows in tables.items() if name.startswith("Time per"))
    prolate = next(rows for name, rows in tables.items() if name.startswith("(b1)"))
    oblate = next(rows for name, rows in tables.items() if name.startswith("(b2)"))
    date = re.search(r"date: (.*)", text)
    fig, axes = plt.subplots(1, 3, figsize=(16, 5))
    for ax, rows, title in ((axes[0], prolate, "prolate (1, 0.2 + g, 0.2): pair e2, e3"),
                            (axes[1], oblate, "oblate (1, 1 - g, 0.2): pair e1, e2")):
        curves = near_degenerate(rows)
        for solver, marker in zip(SOLVERS, "osv^"):
            g, error = curves[solver]
            ax.loglog(g, [max(e, 1e-17) for e in error], marker + "-", label=solver, alpha=0.8)
        g = curves[SOLVERS[0]][0]
        ax.loglog(g, [EPS / x for x in g], "k:", label="eps / g (backward stable)")
        ax.set_xlabel("relative gap g of the near-degenerate pair")
        ax.set_ylabel("worst angle against the exact eigenvectors (rad)")
        ax.set_title(title)
        ax.grid(True, which="both", alpha=0.3)
        ax.invert_xaxis()
    axes[0].legend(loc="upper left", fontsize=8)
    header = timing[0]
    kinds = [row[0] for row in timing[1:]]
    width = 0.8 / len(SOLVERS)
    for k, solver in enumerate(SOLVERS):
        column = header.index(solver)
        ns = [float(row[column].split()[0]) for row in timing[1:]]
        axes[2].bar([i + (k - 1.5) * width for i in range(len(kinds))], ns, width, label=solver)
    axes[2].set_xticks(range(len(kinds)))
    axes[2].set_xticklabels(kinds, rotation=15, fontsize=8)
    axes[2].set_ylim(0, 1.45 * axes[2].get_ylim()[1])  # room for the legend
    axes[2].set_ylabel("ns per tensor (median)")
    axes[2].set_title("time per decomposition")
    axes[2].legend(fontsize=8, loc="upper right")
    fig.suptitle("3x3 symmetric eigen-solvers: error against gap, and time (BenchEigenSolvers, %s)"
                 % (date.group(1) if date else time.strftime("%Y-%m-%d %H:%M UTC",
                                                              time.gmtime())))
    fig.tight_layout()
    fig.savefig(sys.argv[1], dpi=100)
    print("wrote", sys.argv[1])


if __name__ == "__main__":
    main()

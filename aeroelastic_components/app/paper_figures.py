"""Results table and figures of the reference paper's 24-run study (its Table 6 and Figures 11-15).

Plain matplotlib on the Agg backend; every function takes the per-run result dicts
that ``paper_cases.run_paper_cases`` produces (keys as in ``aeroelastic static --json``).
"""
import csv
from pathlib import Path

import matplotlib
import numpy as np

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

COLUMNS = [
    ("model", "model", "{}"),
    ("case", "case", "{}"),
    ("alpha_deg", "alpha (deg)", "{:.1f}"),
    ("altitude", "altitude (m)", "{:.0f}"),
    ("q", "q (Pa)", "{:.1f}"),
    ("CL", "CL", "{:.4f}"),
    ("lift", "lift (N)", "{:.1f}"),
    ("max_translation", "max translation (m)", "{:.5g}"),
    ("max_rotation", "max rotation (rad)", "{:.5g}"),
    ("max_von_mises", "max von Mises (Pa)", "{:.4g}"),
    ("hinge_moment", "hinge moment (N m)", "{:.4g}"),
    ("iterations", "Newton iterations", "{}"),
    ("wall_time", "wall time (s)", "{:.3f}"),
    ("nastran_seconds", "Nastran (s, Table 6)", "{}"),
]


def write_table(results, out_dir):
    """Write ``results.csv`` and ``results.md``; return the markdown text."""
    out_dir = Path(out_dir)
    with open(out_dir / "results.csv", "w", newline="") as fh:
        writer = csv.writer(fh)
        writer.writerow([key for key, _, _ in COLUMNS])
        for r in results:
            writer.writerow([r[key] for key, _, _ in COLUMNS])
    lines = ["| " + " | ".join(h for _, h, _ in COLUMNS) + " |",
             "|" + "---|" * len(COLUMNS)]
    for r in results:
        lines.append("| " + " | ".join(fmt.format(r[key]) for key, _, fmt in COLUMNS) + " |")
    text = "\n".join(lines) + "\n"
    (out_dir / "results.md").write_text(text)
    return text


def _along_span(results, key, ylabel, title, path):
    fig, ax = plt.subplots(figsize=(7, 4.2))
    for r in results:
        ax.plot(r["s"], r[key], label=f"case {r['case']}: alpha {r['alpha_deg']:.0f} deg, "
                                        f"{r['altitude']:.0f} m")
    ax.set_xlabel("arc length along the beam from the root s (m)")
    ax.set_ylabel(ylabel)
    ax.set_title(title)
    ax.grid(True, alpha=0.3)
    ax.legend()
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def plot_cases(results, model_name, out_dir):
    """Figures 13-14: total translation and total rotation along the half span, per case."""
    out_dir = Path(out_dir)
    runs = [r for r in results if r["model"] == model_name]
    paths = [out_dir / "fig13_total_translation.png", out_dir / "fig14_total_rotation.png"]
    _along_span(runs, "translation", "total translation |u| (m)",
                f"Total translation along the beam ({model_name})", paths[0])
    _along_span(runs, "rotation", "total rotation |theta| (rad)",
                f"Total rotation along the beam ({model_name})", paths[1])
    return paths


def plot_element_sizes(results, case, boxes, out_dir):
    """Figure 15: total translation along the beam for the three element sizes (one case)."""
    path = Path(out_dir) / "fig15_translation_element_size.png"
    fig, ax = plt.subplots(figsize=(7, 4.2))
    for r in results:
        if r["case"] == case and r["boxes"] == boxes:
            ax.plot(r["s"], r["translation"], label=f"element size {r['element_size']} m "
                                                    f"({r['n_elements']} elements)")
    ax.set_xlabel("arc length along the beam from the root s (m)")
    ax.set_ylabel("total translation |u| (m)")
    ax.set_title(f"Total translation for three element sizes (case {case}, {boxes} boxes)")
    ax.grid(True, alpha=0.3)
    ax.legend()
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return path


def plot_deformed_beam(run, out_dir):
    """Figures 11-12: the beam line seen from behind (y-z plane), jig and deformed, coloured by
    total translation and total rotation (one run)."""
    paths = []
    for key, label, fname in (("translation", "total translation (m)", "fig11_total_translation_beam.png"),
                              ("rotation", "total rotation (rad)", "fig12_total_rotation_beam.png")):
        fig, ax = plt.subplots(figsize=(7, 3.8))
        x0, u = np.asarray(run["x_struct0"]), np.asarray(run["u_nodes"])
        ax.plot(x0[:, 1], x0[:, 2], "k--", lw=1, label="jig")
        sc = ax.scatter(x0[:, 1] + u[:, 1], x0[:, 2] + u[:, 2], c=run[key], s=6, cmap="viridis")
        fig.colorbar(sc, ax=ax, label=label)
        ax.set_xlabel("y (m)")
        ax.set_ylabel("z (m)")
        ax.set_title(f"{run['model']}, case {run['case']}: deformed beam (z not to scale)")
        ax.legend(loc="upper left")
        fig.tight_layout()
        path = Path(out_dir) / fname
        fig.savefig(path, dpi=120)
        plt.close(fig)
        paths.append(path)
    return paths

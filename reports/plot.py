#!/usr/bin/python3
"""Draws the robustness report's plots from the specifications rayrobust writes.

Usage: /usr/bin/python3 reports/plot.py PLOTS.json OUTDIR [--svg]

PLOTS.json is a list of {"name", "spec"}; each spec has a "kind" (pareto, margin,
ulp_map, distance, policy_primary, policy_secondary) and the numbers to draw, all
computed by rayrobust from results.json (this script computes nothing but layout).
Writes OUTDIR/<name>.png, and with --svg OUTDIR/<name>.svg too (from the same drawn
figure), printing progress to stderr. The figures are drawn in parallel, one process
per core; each file depends only on its specification. Needs Debian's
python3-matplotlib, which only Debian's own interpreter (/usr/bin/python3) sees; exit
status 3 when it is missing.
"""
import json
import multiprocessing
import os
import sys

try:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy
    from matplotlib.colors import ListedColormap
    from matplotlib.ticker import NullLocator
except ImportError:
    sys.stderr.write("matplotlib is missing: install Debian's python3-matplotlib\n")
    sys.exit(3)

# Byte-identical output for identical input: no dates, fixed SVG ids.
plt.rcParams["svg.hashsalt"] = "rayrobust"
plt.rcParams["font.size"] = 9
# Titles at a fixed height above their plot: placed automatically, matplotlib measures every
# tick label of the axes to lift the title clear of them, a fifth of a margin figure's time,
# and no plot here has tick labels above it.
plt.rcParams["axes.titley"] = 1.0
PNG_META = {"Software": None}
SVG_META = {"Date": None, "Creator": None}


def save(fig, outdir, name, svg):
    # A figure with constrained layout, or laid out by hand (plot_grid), already fits its
    # canvas, and cropping it to its tight bounding box costs a fifth of its time; but that
    # layout (matplotlib 3.6) leaves figure legends out (the ULP maps' hangs below the
    # plots), so those are cropped, as are the other figures.
    fits = getattr(fig, "laid_out", False) or (fig.get_layout_engine() is not None and not fig.legends)
    tight = {} if fits else {"bbox_inches": "tight"}
    fig.savefig(f"{outdir}/{name}.png", dpi=110, metadata=PNG_META, **tight)
    if svg:
        fig.savefig(f"{outdir}/{name}.svg", metadata=SVG_META, **tight)
    plt.close(fig)


def plot_grid(rows, cols, width, height, title, legend=0.0, above=0.3):
    """A figure of rows x cols plots of width x height inches each, with a title, laid out
    by hand: constrained layout measures every label in a drawing pass of its own, which
    took 40% of the time of the margin figures, the report's largest. The margins are in
    inches: tick labels and the y label on the left, each plot's title above, the x label
    below, the figure's title on top, and `legend` inches at the bottom for a legend that
    the plots share (shared_legend)."""
    left, right, below, top = 0.75, 0.15, 0.5, 0.3
    fig_w = cols * (left + width + right)
    fig_h = top + rows * (above + height + below) + legend
    fig, axes = plt.subplots(rows, cols, figsize=(fig_w, fig_h), squeeze=False)
    fig.subplots_adjust(left=left / fig_w, right=1 - right / fig_w, bottom=(below + legend) / fig_h,
                        top=1 - (top + above) / fig_h, wspace=(left + right) / width,
                        hspace=(above + below) / height)
    fig.suptitle(title, y=1 - 0.05 / fig_h, va="top")
    fig.laid_out = True
    return fig, axes


def legend_height(entries, ncol, line=0.13):
    """Inches for a legend of `entries` in `ncol` columns, in 6-point type."""
    return 0.2 + line * ((entries + ncol - 1) // ncol)


def series_styles(labels):
    """A colour and line style per label, the same in every plot of a figure, so that one
    legend serves them all (a plot's own colour cycle would shift where a series is absent)."""
    cycle = plt.get_cmap("tab10")
    return {label: {"color": cycle(i % 10), "linestyle": ("-", "--", ":", "-.")[i // 10 % 4]}
            for i, label in enumerate(labels)}


def shared_legend(fig, axes, ncol):
    """One legend for every plot of the figure, at its bottom, of the series they draw (each
    label once): a legend per plot was a third of the time of the margin figures, which
    draw the same kernels in every plot."""
    handles = {}
    for ax in (a for row in axes for a in row):
        for h, label in zip(*ax.get_legend_handles_labels()):
            handles.setdefault(label, h)
    if handles:
        fig.legend(list(handles.values()), list(handles.keys()), loc="lower center", ncol=ncol,
                   fontsize=6, frameon=False, bbox_to_anchor=(0.5, 0.0))


def log_scale(ax, x=False, y=True, minor=True):
    """Logarithmic axes, decades ticked and labelled; minor=False leaves the unlabelled
    ticks between decades out, for the axes of rates from 1e-6 to 1 (the margin, policy and
    secondary-ray plots): with seven decades a side, laying them out took half of the
    report's time."""
    for on, axis, scale in ((x, ax.xaxis, ax.set_xscale), (y, ax.yaxis, ax.set_yscale)):
        if on:
            scale("log")
            if not minor:
                axis.set_minor_locator(NullLocator())


def pareto(spec):
    fig, axes = plot_grid(1, 1, 7.1, 4.2, "Robustness against speed (circles float, squares double; ringed: Pareto front)")
    ax = axes[0][0]
    families = sorted({p["family"] for p in spec["points"]})
    cmap = plt.get_cmap("tab10")
    for k, fam in enumerate(families):
        pts = [p for p in spec["points"] if p["family"] == fam and p["ns"] >= 0]
        if not pts:
            continue
        xs = [p["ns"] for p in pts]
        ys = [max(p["error_rate"], 1e-7) for p in pts]
        marker = ["o" if p["scalar"] == "float" else "s" for p in pts]
        for x, y, m in zip(xs, ys, marker):
            ax.scatter([x], [y], color=cmap(k % 10), marker=m, s=28)
        front = sorted((p["ns"], max(p["error_rate"], 1e-7)) for p in pts if p["pareto"])
        if front:
            ax.plot([f[0] for f in front], [f[1] for f in front], color=cmap(k % 10), lw=1,
                    label=f"{fam} (front)")
            ax.scatter([f[0] for f in front], [f[1] for f in front], facecolors="none",
                       edgecolors="black", s=70, lw=0.8)
        for p in pts:
            ax.annotate(p["label"], (p["ns"], max(p["error_rate"], 1e-7)), fontsize=6,
                        xytext=(3, 2), textcoords="offset points")
    log_scale(ax, x=True)
    ax.set_xlabel("ns per test (kernel alone)")
    ax.set_ylabel("wrong answers per case (1e-7 = none)")
    ax.legend(fontsize=7)
    return fig


def margin(spec):
    classes = spec["classes"]
    names = list(classes.keys())
    cols = min(3, len(names)) or 1
    rows = (len(names) + cols - 1) // cols
    labels = list(dict.fromkeys(s["label"] for series in classes.values() for s in series if s["buckets"]))
    style = series_styles(labels)
    ncol = 2 * cols
    fig, axes = plot_grid(rows, cols, 4.1, 2.4, f"{spec['family']}: error rate against margin",
                          legend_height(len(labels), ncol))
    for i, cls in enumerate(names):
        ax = axes[i // cols][i % cols]
        for s in classes[cls]:
            if s["buckets"]:
                ax.plot(s["buckets"], [max(r, 1e-6) for r in s["rates"]], marker=".", lw=1, label=s["label"],
                        **style[s["label"]])
        log_scale(ax, minor=False)
        ax.set_ylim(5e-7, 1.5)
        ax.set_title(cls)
        ax.set_xlabel("margin bucket log2|margin|")
        ax.set_ylabel("error rate (1e-6 = none)")
    for j in range(len(names), rows * cols):
        axes[j // cols][j % cols].axis("off")
    shared_legend(fig, axes, ncol)
    return fig


def code_grids(panels, legend, colours, size_of, title_of, title_size, legend_columns, suptitle):
    """Panels of cells coloured by their code (an index into legend), row 0 at the bottom:
    the ULP maps' and the mesh level's camera images, laid out by hand (plot_grid) with the
    legend below them."""
    cols = min(3, len(panels)) or 1
    rows = (len(panels) + cols - 1) // cols
    lines = max(title_of(m).count("\n") + 1 for m in panels)
    fig, axes = plot_grid(rows, cols, 3.6, 3.6, suptitle, legend_height(len(legend), legend_columns, 0.17),
                          above=0.1 + 0.13 * lines)
    cmap = ListedColormap([colours.get(name, "#777777") for name in legend])
    for i, m in enumerate(panels):
        ax = axes[i // cols][i % cols]
        w, h = size_of(m)
        # One code per cell, a digit each: the string's bytes less "0", row by row.
        grid = (numpy.frombuffer(m["codes"].encode("ascii"), dtype=numpy.uint8) - ord("0")).reshape(h, w)
        ax.imshow(grid, cmap=cmap, vmin=-0.5, vmax=len(legend) - 0.5, interpolation="nearest", origin="lower")
        ax.set_title(title_of(m), fontsize=title_size)
        ax.set_xticks([])
        ax.set_yticks([])
    for j in range(len(panels), rows * cols):
        axes[j // cols][j % cols].axis("off")
    handles = [matplotlib.patches.Patch(color=colours.get(n, "#777777"), label=n) for n in legend]
    fig.legend(handles=handles, loc="lower center", bbox_to_anchor=(0.5, 0.0), ncol=legend_columns, fontsize=7,
               frameon=False)
    return fig


def ulp_map(spec):
    maps = spec["maps"]
    legend = maps[0]["legend"]
    colours = {"correct_miss": "#e8e8e8", "correct_hit": "#8ab6d6", "false_hit": "#d62728",
               "false_miss": "#ff9f1c", "boundary": "#2ca02c", "wrong_root": "#9467bd",
               "nonfinite": "#000000", "no_convergence": "#8c564b"}
    return code_grids(maps, legend, colours, lambda m: (m["width"], m["height"]), lambda m: m["kernel"], 8,
                      len(legend), f"{maps[0]['map']}, {maps[0]['scalar']}: {maps[0]['width']} x {maps[0]['height']} one-ULP steps of the direction")


def mesh_image(spec):
    images = spec["images"]
    colours = {"miss": "#f2f2f2", "hit": "#8ab6d6", "boundary": "#2ca02c", "leak": "#d62728",
               "false_hit": "#ff9f1c", "false_cull": "#e377c2", "wrong_nearest": "#9467bd",
               "sliver_loss": "#000000"}
    return code_grids(images, images[0]["legend"], colours, lambda m: (m["size"], m["size"]),
                      lambda m: f"{m['structure']} / {m['box']}\n{m['kernel']} / {m['traversal']}", 7, 4,
                      f"{images[0]['scene']}, {images[0]['scalar']}: outcome per camera ray")


def distance(spec):
    fig, axes = plot_grid(1, 1, 7.1, 3.7, f"{spec['family']}: t error against distance (far_origin)")
    ax = axes[0][0]
    for s in spec["series"]:
        if s["decades"]:
            ax.plot(s["decades"], [max(v, 0.5) for v in s["p99"]], marker="o", lw=1, label=s["label"])
    log_scale(ax)
    ax.set_xlabel("distance from the origin: 10^k sizes of the primitive")
    ax.set_ylabel("t error p99 (ULPs)")
    ax.legend(fontsize=6, ncol=2)
    return fig


def policy_primary(spec):
    fig, axes = plot_grid(1, 1, 7.1, 4.2, "Primary rays: what each policy parameter buys and costs")
    ax = axes[0][0]
    for s in spec["series"]:
        ax.plot([max(v, 1e-6) for v in s["false_hit"]], [max(v, 1e-6) for v in s["false_miss"]],
                marker=".", lw=1, label=s["label"])
    log_scale(ax, x=True, minor=False)
    ax.set_xlabel("false hit rate (1e-6 = none)")
    ax.set_ylabel("false miss + leak rate (1e-6 = none)")
    ax.legend(fontsize=5, ncol=2)
    return fig


def policy_secondary(spec):
    scales = spec["scales"]
    cols = 3
    rows = (len(scales) + cols - 1) // cols
    # The legend in a row of its own below the plots, as tall as its entries need: with
    # plugin kernels there are dozens of series, more than a plot's corner holds.
    ncol = 4
    legend_height = 0.3 + 0.13 * ((len(spec["series"]) + ncol - 1) // ncol)
    fig = plt.figure(figsize=(5 * cols, 3.6 * rows + legend_height), constrained_layout=True)
    grid = fig.add_gridspec(rows + 1, cols, height_ratios=[3.6] * rows + [legend_height])
    axes = [[fig.add_subplot(grid[r, c]) for c in range(cols)] for r in range(rows)]
    legend_ax = fig.add_subplot(grid[rows, :])
    legend_ax.axis("off")
    for i, sc in enumerate(scales):
        ax = axes[i // cols][i % cols]
        for s in spec["series"]:
            per = s["scales"].get(str(sc))
            if not per:
                continue
            ax.plot([max(v, 1e-5) for v in per["lost_contact"]], [max(v, 1e-5) for v in per["self_hit"]],
                    marker=".", lw=1, label=s["label"])
        log_scale(ax, x=True, minor=False)
        ax.set_title(f"scene scale 2^{sc}")
        ax.set_xlabel("lost contact rate (1e-5 = none)")
        ax.set_ylabel("self-hit rate (1e-5 = none)")
    for j in range(len(scales), rows * cols):
        axes[j // cols][j % cols].axis("off")
    handles = {}
    for row in axes:
        for ax in row:
            for h, label in zip(*ax.get_legend_handles_labels()):
                handles.setdefault(label, h)
    legend_ax.legend(list(handles.values()), list(handles.keys()), loc="upper center", ncol=ncol,
                     fontsize=6, frameon=False)
    fig.suptitle("Secondary rays: self-hit against lost contact, per scene scale")
    return fig


KINDS = {"pareto": pareto, "margin": margin, "ulp_map": ulp_map, "mesh_image": mesh_image, "distance": distance,
         "policy_primary": policy_primary, "policy_secondary": policy_secondary}


def draw(task):
    """Draws one plot; returns its name and the error that stopped it, or None."""
    p, outdir, svg = task
    try:
        save(KINDS[p["spec"].get("kind")](p["spec"]), outdir, p["name"], svg)
        return p["name"], None
    except Exception as e:  # one bad plot must not lose the others
        return p["name"], f"{p['spec'].get('kind')}: {e}"


def main():
    args = [a for a in sys.argv[1:] if a != "--svg"]
    if len(args) != 2:
        sys.stderr.write(__doc__)
        return 2
    with open(args[0]) as f:
        plots = json.load(f)
    tasks = [(p, args[1], "--svg" in sys.argv[1:]) for p in plots]
    workers = min(len(tasks), len(os.sched_getaffinity(0))) or 1
    failed = 0
    with multiprocessing.get_context("fork").Pool(workers) as pool:
        for i, (name, error) in enumerate(pool.imap_unordered(draw, tasks)):
            sys.stderr.write(f"\rplots: {i + 1}/{len(plots)} {name:<40}")
            sys.stderr.flush()
            if error:
                failed += 1
                sys.stderr.write(f"\nplot {name} failed: {error}\n")
    sys.stderr.write("\n")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())

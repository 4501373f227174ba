"""Drawing one run at chosen iterations: the room's grid with each cell's
lamp count, where the motes stand and what they did, and the rewards."""

CELL = {0: ".", 1: "o"}     # dark, lit once; anything more is over-lit
OVERLIT = "#"


def default_iterations(iterations):
    return sorted({0, iterations // 100, iterations // 10, iterations - 1})


def _grid(setting, performed):
    counts = setting.cells([int(c) for c in performed])
    marks = {pos: k + 1 for k, pos in enumerate(setting.positions)}
    return counts, marks


def draw_text(setting, result, out):
    print("%s on %s, %s environment, seed %d: %s" % (
        result["algorithm"].upper(), result["setting_name"], result["environment"], result["seed"],
        "converged at iteration %d" % result["convergence_iteration"] if result["converged"]
        else "not converged"), file=out)
    print("cells: . dark, o lit once, # over-lit; a digit is a mote (its cell drawn by its number)", file=out)
    for snap in result["snapshots"]:
        counts, marks = _grid(setting, snap["performed"])
        print(file=out)
        print("iteration %d: chosen %s, performed %s, greedy %s, global reward %d" % (
            snap["iteration"], snap["chosen"], snap["performed"], snap["greedy"], snap["global_reward"]),
            file=out)
        rows = []
        for r in range(setting.rows):
            line = ""
            for c in range(setting.cols):
                n = counts[r][c]
                line += str(marks[(r, c)]) if (r, c) in marks else CELL.get(n, OVERLIT)
                line += " "
            rows.append(line.rstrip())
        side = ["mote %d: lamp %s, state %s, reward %d" % (k + 1, snap["performed"][k], snap["states"][k],
                                                          snap["local_rewards"][k])
                for k in range(setting.motes)]
        for i, line in enumerate(rows):
            extra = side[i] if i < len(side) else ""
            print("  %-*s   %s" % (2 * setting.cols, line, extra), file=out)


def draw_png(setting, result, path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.colors import ListedColormap

    snaps = result["snapshots"]
    fig, axes = plt.subplots(1, len(snaps), figsize=(3.2 * len(snaps), 3.8), squeeze=False)
    cmap = ListedColormap(["#303030", "#f5d76e", "#e0603a"])
    for ax, snap in zip(axes[0], snaps):
        counts, _ = _grid(setting, snap["performed"])
        ax.imshow([[min(n, 2) for n in row] for row in counts], cmap=cmap, vmin=0, vmax=2)
        for k, (r, c) in enumerate(setting.positions):
            ax.text(c, r, "%d:%s" % (k + 1, snap["performed"][k]), ha="center", va="center",
                    fontsize=8, color="black", bbox=dict(boxstyle="round,pad=0.15", fc="white", lw=0))
        ax.set_title("iteration %d\nR = %d, greedy %s" % (snap["iteration"], snap["global_reward"],
                                                         snap["greedy"]), fontsize=9)
        ax.set_xticks([])
        ax.set_yticks([])
    fig.suptitle("%s on %s (%s, seed %d): dark / lit once / over-lit" % (
        result["algorithm"].upper(), result["setting_name"], result["environment"], result["seed"]),
        fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)

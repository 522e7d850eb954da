"""The sweep's figures (matplotlib, PNG and SVG): the share of configurations with each
communication type against the number of divergences on, and the distribution of the
planning time per configuration."""

from __future__ import annotations

import os

from .worker import COMM_TYPES


def write_plots(rows: list[dict], planners: tuple[str, ...], directory: str) -> list[str]:
    """Both figures as PNG and SVG in `directory`; the paths written."""
    import matplotlib
    matplotlib.use("Agg")              # files only: no display needed
    import matplotlib.pyplot as plt
    written = []
    first = [r for r in rows if r["planner"] == planners[0]]
    ks = sorted({r["divergences"] for r in first})
    fig, ax = plt.subplots(figsize=(6.4, 4.0))
    for c in COMM_TYPES + ("communication",):
        share = []
        for k in ks:
            at = [r for r in first if r["divergences"] == k]
            share.append(100 * sum(1 for r in at if r[c]) / len(at))
        label = "any communication" if c == "communication" else c
        ax.plot(ks, share, marker="o", label=label, linestyle="--" if c == "communication" else "-")
    ax.set_xlabel("divergences on")
    ax.set_ylabel("configurations with the action (%)")
    ax.set_ylim(-2, 102)
    ax.set_xticks(ks)
    ax.set_title(f"communication by number of divergences ({planners[0]} planner)")
    ax.legend()
    fig.tight_layout()
    written += _save(fig, os.path.join(directory, "communication_by_divergences"))
    plt.close(fig)

    fig, ax = plt.subplots(figsize=(6.4, 4.0))
    for p in planners:
        ax.hist([r["time_s"] for r in rows if r["planner"] == p], bins=40, alpha=0.6, label=p)
    ax.set_xlabel("planning time per configuration (s)")
    ax.set_ylabel("configurations")
    ax.set_title("planning time")
    ax.legend()
    fig.tight_layout()
    written += _save(fig, os.path.join(directory, "planning_time"))
    plt.close(fig)
    return written


def _save(fig, stem: str) -> list[str]:
    out = []
    for ext in ("png", "svg"):
        fig.savefig(f"{stem}.{ext}", format=ext)
        out.append(f"{stem}.{ext}")
    return out

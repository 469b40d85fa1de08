"""The one style of hhv's figures, and writing them: PNG files for the command-line scripts, SVG
text for the report's page (text kept as text, no external references)."""
import io
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

RC = {
    "figure.dpi": 110,
    "font.size": 9,
    "axes.titlesize": 9,
    "axes.labelsize": 9,
    "legend.fontsize": 7,
    "axes.grid": True,
    "grid.alpha": 0.3,
    "svg.fonttype": "none",
    "svg.hashsalt": "hhv",  # the same figure gives the same SVG text
    "axes.prop_cycle": matplotlib.cycler(color=["#1f77b4", "#d62728", "#2ca02c", "#ff7f0e", "#9467bd",
                                                "#8c564b", "#e377c2", "#7f7f7f"]),
}
plt.rcParams.update(RC)


def subplots(*args, **kwargs):
    """plt.subplots in hhv's style."""
    return plt.subplots(*args, **kwargs)


def title(fig, text):
    fig.suptitle(text)
    fig.tight_layout()
    return fig


def legend(ax, **kwargs):
    """A legend when the axes have labelled artists."""
    if ax.get_legend_handles_labels()[0]:
        ax.legend(**kwargs)


def save_png(fig, path):
    fig.savefig(path, dpi=110, bbox_inches="tight")
    plt.close(fig)
    return path


def svg(fig):
    """The figure as SVG text to embed in HTML (no XML prolog), closed afterwards."""
    buf = io.StringIO()
    fig.savefig(buf, format="svg", bbox_inches="tight", metadata={"Date": None})
    plt.close(fig)
    text = buf.getvalue()
    return text[text.index("<svg"):]


def out_path(path, outdir, suffix=".png"):
    """OUTDIR/<file stem><suffix>."""
    return os.path.join(outdir, os.path.splitext(os.path.basename(path))[0] + suffix)

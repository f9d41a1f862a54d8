"""Helpers shared by beltlab's plot scripts (matplotlib, Agg)."""
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def save(fig, folder, name):
    """Writes fig as folder/name (PNG, 120 dpi), closes it and prints the path."""
    path = os.path.join(folder, name)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)
    print(path)


def finish_panels(fig, axes, used, out):
    """A legend on the first panel, the unused panels hidden, the figure written to out."""
    if used:
        axes[0].legend(fontsize=7)
    for ax in axes[used:]:
        ax.axis("off")
    fig.tight_layout()
    fig.savefig(out, dpi=120)
    plt.close(fig)

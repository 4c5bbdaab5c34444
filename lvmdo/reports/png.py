"""The plot modules' one way to write a figure: tight layout, PNG at 100 dpi, closed, listed."""
from __future__ import annotations

import os
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


class PngWriter:
    """Writes figures into ``output_dir`` (created); :attr:`paths` lists what it wrote."""

    def __init__(self, output_dir: str | os.PathLike, dpi: int = 100):
        self.out = Path(output_dir)
        self.out.mkdir(parents=True, exist_ok=True)
        self.dpi = dpi
        self.paths: list[Path] = []

    def save(self, fig, stem: str) -> Path:
        fig.tight_layout()
        path = self.out / f"{stem}.png"
        fig.savefig(path, dpi=self.dpi)
        plt.close(fig)
        self.paths.append(path)
        return path

"""Remake the small synthetic logs in data/ (seeded, byte-stable):

    python data/synthetic.py

- sagittal_dd_synthetic.csv: DD rows (X, DX; swing) from an analytic
  demonstrator, swing = 0.12 X + 0.25 DX (clipped), plus noise;
- sagittal_id.csv: ID rows (X, swing; X_next) from the model X_next = X - 6 swing;
- sagittal_dd_observer.csv: the same demonstrator as a human observer reports
  it: intervals, fuzzy numbers and words, with missing cells and reliability 0.7.

Logs recorded from the PyBullet biped are made by `lnhd simulate --record-dd`.
"""

from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent


def fmt(v: float) -> str:
    return f"{v:.6g}"


def demonstrator(x, dx):
    return np.clip(0.12 * x + 0.25 * dx, -0.01, 0.01)


def main():
    rng = np.random.default_rng(20261212)
    n = 400
    x = rng.uniform(-0.06, 0.06, n)
    dx = rng.uniform(-0.02, 0.02, n)
    swing = demonstrator(x, dx) + rng.normal(0, 0.0003, n)
    lines = ["# kind: DD", "# source: synthetic demonstrator swing = 0.12 X + 0.25 DX",
             "# reliability: 1.0", "X,DX,swing"]
    lines += [f"{fmt(a)},{fmt(b)},{fmt(c)}" for a, b, c in zip(x, dx, swing)]
    (HERE / "sagittal_dd_synthetic.csv").write_text("\n".join(lines) + "\n")

    x = rng.uniform(-0.06, 0.06, n)
    u = rng.uniform(-0.01, 0.01, n)
    nxt = np.clip(x - 6.0 * u, -0.06, 0.06) + rng.normal(0, 0.002, n)
    lines = ["# kind: ID", "# source: synthetic model X_next = X - 6 swing", "X,swing,X_next"]
    lines += [f"{fmt(a)},{fmt(b)},{fmt(c)}" for a, b, c in zip(x, u, nxt)]
    (HERE / "sagittal_id.csv").write_text("\n".join(lines) + "\n")

    words = ["NM", "NS", "ZE", "PS", "PM"]
    lines = ["# kind: DD", "# source: human observer of the demonstrator", "# reliability: 0.7",
             "X,DX,swing"]
    for k in range(60):
        a, b = rng.uniform(-0.06, 0.06), rng.uniform(-0.02, 0.02)
        c = float(demonstrator(a, b))
        form = k % 4
        if form == 0:  # intervals around the truth
            cells = [f'"[{fmt(a - 0.004)}, {fmt(a + 0.004)}]"', f'"[{fmt(b - 0.001)}, {fmt(b + 0.001)}]"',
                     f'"[{fmt(c - 0.0005)}, {fmt(c + 0.0005)}]"']
        elif form == 1:  # fuzzy numbers
            cells = [f'"tri({fmt(a - 0.01)}, {fmt(a)}, {fmt(a + 0.01)})"', fmt(b),
                     f'"tri({fmt(c - 0.002)}, {fmt(c)}, {fmt(c + 0.002)})"']
        elif form == 2:  # words
            cells = [words[int(np.clip(round((a + 0.06) / 0.03), 0, 4))],
                     words[int(np.clip(round((b + 0.02) / 0.01), 0, 4))],
                     words[int(np.clip(round((c + 0.01) / 0.005), 0, 4))]]
        else:
            cells = [fmt(a), fmt(b), fmt(c)]
        if k % 13 == 5:
            cells[k % 3] = ""  # the observer missed one
        lines.append(",".join(cells))
    (HERE / "sagittal_dd_observer.csv").write_text("\n".join(lines) + "\n")


if __name__ == "__main__":
    main()

"""The C program that checks an export against lnhd and times it: tests/test_export.py and
benchmarks/export.py drive it.

``check`` mode reads rows of doubles on stdin (a rule base's inputs, or a tick's
observation) and writes doubles on stdout (its output, or the tick's command), in the
machine's byte order, so that 100,000 rows cross in one read and one write. ``time``
mode evaluates the rows it read again and again and prints the nanoseconds one
evaluation took.
"""

from __future__ import annotations

import os
import shutil
import subprocess
from pathlib import Path

import numpy as np

from lnhd_cli.errors import WorkError
from lnhd_cli.export.cfile import CExport

STRICT = ["-std=c99", "-Wall", "-Wextra", "-Werror", "-pedantic"]
OBSERVATION = ("x", "dx", "y", "dy", "phase", "foot", "dt")  # a tick's row, as lnhd_observation
COMMAND = ("swing", "sway", "shift_x", "shift_y")  # what a tick writes, as lnhd_command

_MAIN = """\
#include <stdio.h>
#include <stdlib.h>
#include <time.h>
#include "{header}"

static double evaluate(int which, const double *in)
{{
    switch (which) {{
{cases}
    }}
    return 0;
}}

int main(int argc, char **argv)
{{
    int which = argc > 1 ? atoi(argv[1]) : 0;
    long repeat = argc > 2 ? atol(argv[2]) : 0, size = 1 << 16, n = 0, k, r;
    double *in = malloc(sizeof(double) * size), out, sum = 0;
    size_t width = {width}, got;
    while (in && (got = fread(in + n, sizeof(double), size - n, stdin)) > 0) {{
        n += (long)got;
        if (n == size)
            in = realloc(in, sizeof(double) * (size *= 2));
    }}
    if (!in)
        return 2;
    n /= (long)width;
    if (repeat > 0) {{
        clock_t start = clock();
        for (r = 0; r < repeat; r++)
            for (k = 0; k < n; k++)
                sum += evaluate(which, in + k * width);
        printf("%.6f %g\\n", 1e9 * (double)(clock() - start) / CLOCKS_PER_SEC / ((double)repeat * n), sum);
        return 0;
    }}
    {loop}
    free(in);
    return 0;
}}
"""

_RULES_LOOP = """for (k = 0; k < n; k++) {
        out = evaluate(which, in + k * width);
        fwrite(&out, sizeof(double), 1, stdout);
    }"""

_CONTROLLER_LOOP = """{{
        {prefix}_state state;
        {prefix}_command command;
        {prefix}_init(&state);
        for (k = 0; k < n; k++) {{
            const double *o = in + k * width;
            {prefix}_observation obs;
            double row[4];
            obs.x = o[0];
            obs.dx = o[1];
            obs.y = o[2];
            obs.dy = o[3];
            obs.phase = o[4];
            obs.foot = (int)o[5];
            obs.dt = o[6];
            {prefix}_step(&state, &obs, &command);
            row[0] = command.swing;
            row[1] = command.sway;
            row[2] = command.shift_x;
            row[3] = command.shift_y;
            fwrite(row, sizeof(double), 4, stdout);
        }}
        (void)out;
        (void)evaluate;
    }}"""


def compiler() -> str | None:
    """The C compiler: $CC, else cc, gcc or clang on the PATH (None: there is none)."""
    for name in [os.environ.get("CC"), "cc", "gcc", "clang"]:
        if name and shutil.which(name):
            return shutil.which(name)
    return None


def rules_main(export: CExport, functions: list[tuple[str, int]], real: str) -> str:
    """A main that evaluates ``functions`` ((symbol, number of inputs)) on the rows it reads:
    argv[1] picks the function (its index)."""
    width = max(n for _, n in functions)
    cases = []
    for k, (symbol, n) in enumerate(functions):
        args = ", ".join(f"({real})in[{i}]" for i in range(n))
        cases.append(f"    case {k}:\n        return (double){symbol}_eval({args});")
    return _MAIN.format(header=f"{export.name}.h", cases="\n".join(cases), width=width,
                        loop=_RULES_LOOP)


def controller_main(export: CExport, prefix: str) -> str:
    """A main that steps the controller through the ticks it reads (rows of OBSERVATION); in
    time mode, one tick of a fresh state per row."""
    step = (f"    case 0:\n        {{\n            {prefix}_state state;\n"
            f"            {prefix}_command command;\n            {prefix}_observation obs;\n"
            "            obs.x = in[0];\n            obs.dx = in[1];\n            obs.y = in[2];\n"
            "            obs.dy = in[3];\n            obs.phase = in[4];\n"
            "            obs.foot = (int)in[5];\n            obs.dt = in[6];\n"
            f"            {prefix}_init(&state);\n            {prefix}_step(&state, &obs, &command);\n"
            "            return command.shift_x + command.shift_y;\n        }")
    return _MAIN.format(header=f"{export.name}.h", cases=step, width=len(OBSERVATION),
                        loop=_CONTROLLER_LOOP.format(prefix=prefix))


def build(export: CExport, main: str, folder: Path, *, flags: tuple[str, ...] = ("-O2",),
          cc: str | None = None) -> Path:
    """Write the export and ``main`` into ``folder`` and compile them with :data:`STRICT`
    warnings (any warning fails); returns the program. Also leaves NAME.o there."""
    cc = cc or compiler()
    if cc is None:
        raise WorkError("no C compiler found: set CC or install cc")
    folder.mkdir(parents=True, exist_ok=True)
    for name, text in export.files.items():
        (folder / name).write_text(text)
    (folder / "main.c").write_text(main)
    program = folder / export.name
    for command in ([cc, *STRICT, *flags, "-c", f"{export.name}.c", "-o", f"{export.name}.o"],
                    [cc, *STRICT, *flags, "main.c", f"{export.name}.o", "-o", program.name, "-lm"]):
        done = subprocess.run(command, cwd=folder, capture_output=True, text=True)
        if done.returncode:
            raise WorkError(f"{' '.join(command)} failed:\n{done.stderr}")
    return program


def run(program: Path, which: int, rows: np.ndarray, width: int) -> np.ndarray:
    """The program's outputs for ``rows`` (each padded to ``width`` inputs): check mode."""
    data = np.zeros((len(rows), width))
    data[:, :rows.shape[1]] = rows
    done = subprocess.run([str(program), str(which)], input=data.astype(np.float64).tobytes(),
                          capture_output=True)
    if done.returncode:
        raise WorkError(f"{program} failed ({done.returncode}): {done.stderr.decode()}")
    return np.frombuffer(done.stdout, dtype=np.float64)


def nanoseconds(program: Path, which: int, rows: np.ndarray, width: int, repeat: int) -> float:
    """Nanoseconds per evaluation of function ``which`` over ``rows``, ``repeat`` times."""
    data = np.zeros((len(rows), width))
    data[:, :rows.shape[1]] = rows
    done = subprocess.run([str(program), str(which), str(repeat)],
                          input=data.astype(np.float64).tobytes(), capture_output=True, check=True)
    return float(done.stdout.split()[0])


def object_size(folder: Path, name: str) -> dict[str, int]:
    """Bytes of NAME.o by section kind (``size -A``): ``code`` (.text), ``tables`` (constant
    data: .rodata, and .data.rel.ro, the constant tables that hold addresses, which a
    position-independent object relocates once at load) and ``writable`` (.data, .bss: state
    between calls; an export has none). Unwind tables (.eh_frame) and notes are not counted:
    a microcontroller's build leaves them out. Without ``size``: the object file's bytes."""
    size = shutil.which("size")
    if size is None:
        return {"object": (folder / f"{name}.o").stat().st_size}
    done = subprocess.run([size, "-A", f"{name}.o"], cwd=folder, capture_output=True,
                          text=True, check=True)
    found = {"code": 0, "tables": 0, "writable": 0}
    for line in done.stdout.splitlines():
        parts = line.split()
        if len(parts) < 2 or not parts[1].isdigit():
            continue
        section, bytes_ = parts[0], int(parts[1])
        if section.startswith(".text"):
            found["code"] += bytes_
        elif section.startswith((".rodata", ".data.rel.ro")):
            found["tables"] += bytes_
        elif section.startswith((".data", ".bss", ".sdata", ".sbss")):
            found["writable"] += bytes_
    return found

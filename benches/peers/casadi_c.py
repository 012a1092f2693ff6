"""CasADi-generated C for the closed loop with a hand-written C RK4 loop: `casadi_c.py PROBLEM
BUILD_DIR` writes BUILD_DIR/rhs.c and rhs.h (CasADi's CodeGenerator on the SX right-hand
side of casadi_loop.py, as a Function rhs(t, y) -> dy), the initial state BUILD_DIR/y0.txt,
and compiles rk4.c against the generated code with `gcc CFLAGS` into BUILD_DIR/rk4. Prints
JSON: the command that runs the loop (append DT) and the compiler flags.

CFLAGS = -O3, what a user compiling CasADi's C would write; no -march=native, so the binary
uses the baseline x86-64 instruction set, as elsync's release build does."""

import json
import subprocess
import sys
from pathlib import Path

import casadi as ca
import casadi_loop
import closed_loop

CFLAGS = ["-O3"]
DRIVER = Path(__file__).resolve().parent / "rk4.c"


def build(problem, out):
    out.mkdir(parents=True, exist_ok=True)
    t, y, dy = casadi_loop.build(problem)
    cg = ca.CodeGenerator("rhs.c", {"with_header": True})
    cg.add(ca.Function("rhs", [t, y], [dy]))
    cg.generate(f"{out}/")
    y0 = out / "y0.txt"
    y0.write_text(" ".join(repr(float(v)) for v in problem["y0"]) + "\n")
    binary = out / "rk4"
    cmd = ["gcc", *CFLAGS, f"-I{out}", DRIVER, out / "rhs.c", "-o", binary, "-lm"]
    subprocess.run(cmd, check=True)
    return [str(binary), str(y0), repr(float(problem["horizon"]))]


def main():
    problem_file, out = sys.argv[1], Path(sys.argv[2])
    command = build(closed_loop.load(problem_file), out)
    print(json.dumps({"command": command, "cflags": " ".join(CFLAGS)}))


if __name__ == "__main__":
    main()

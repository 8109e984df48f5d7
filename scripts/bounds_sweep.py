"""Adversarial variants of every class of failure the reliability work fixed, none of them in
the tests: each runs under `/usr/bin/time` with a 60 s cap, and the sweep fails when one takes
more than 10 s or 1 GiB, panics, or ends without a clear result.

    python3 scripts/bounds_sweep.py "$(scripts/cargo-bin hybrid --release)" \
        target/release/examples/expand_calls

(`cargo build --release -p tests --example expand_calls` builds the second.) Prints one line
per variant: seconds, MiB, exit status, and the first line of the message.
"""
import json
import os
import random
import subprocess
import sys
import tempfile

HYBRID, EXPAND = os.path.abspath(sys.argv[1]), os.path.abspath(sys.argv[2])
DIR = tempfile.mkdtemp(prefix="bounds-sweep-")
Q = "theta1=0.1,theta2=0.2,theta3=0.3,theta4=0.4,theta5=0.5,L4=60"
ACTIVE = "theta2=1.0471975511965976,L2=49,L3=81,L4=60,L5=59,L6=70"
rng = random.Random(2026)


def path(name):
    return os.path.join(DIR, name)


def write(name, text, mode="w"):
    with open(path(name), mode) as f:
        f.write(text)
    return path(name)


def digits(n):
    return "".join(rng.choice("123456789") for _ in range(n))


def chain(rows, joints, extra=""):
    return (f"chain Sweep {{ convention: distal; columns: theta, d, a, alpha; {extra} "
            f"joints {{ revolute {', '.join(joints)}; }} table {{ {' '.join(rows)} }} }}")


def model(name, text):
    return [EXPAND, write(name, text), "1"]


def cases():
    hybrid = open(os.path.join(os.path.dirname(__file__), "..", "generated", "models", "hybrid.dh")).read()
    puma = open(os.path.join(os.path.dirname(__file__), "..", "generated", "models", "puma560.dh")).read()
    yield "1 singular, L4 = 1e-305", [HYBRID, "singular", "--q", Q.replace("L4=60", "L4=1e-305")]
    yield "1 singular, theta4 = 9e99", [HYBRID, "singular", "--q", Q.replace("theta4=0.4", "theta4=9e99")]
    yield "1 singular, h1 = 1e-99", [HYBRID, "singular", "--q", Q, "--params", "h1=1e-99"]
    yield "1 fk, L5 = 9.9e99", [HYBRID, "fk", "--active", ACTIVE.replace("L5=59", "L5=9.9e99")]
    deep = "<robot name=\"r\">" + "<visual>" * 50_000 + "</visual>" * 50_000 + "</robot>"
    write("deep.urdf", deep)
    yield "2 URDF, 50,000 nested visuals", model("deep.dh", 'chain R { urdf: "deep.urdf", base: "a", tip: "b"; }')
    yield "2 mjcf of it", [HYBRID, "mjcf", path("deep.dh")]
    sib = "<robot name=\"r\">" + "".join(f"<link name=\"l{k}\"/>" for k in range(30_000)) + "</robot>"
    write("siblings.urdf", sib)
    yield "2 URDF, 30,000 sibling links", model("sib.dh", 'chain R { urdf: "siblings.urdf", base: "l0", tip: "l29999"; }')
    assert "theta4 from L5 + L6;" in hybrid
    yield "3 forward plan without theta4", model("fwd.dh", hybrid.replace("theta4 from L5 + L6;", ""))
    os.symlink("/dev/zero", path("zero.urdf"))
    yield "4 urdf: a link to /dev/zero", model("zero.dh", 'chain R { urdf: "zero.urdf", base: "a", tip: "b"; }')
    os.mkfifo(path("fifo.urdf"))
    yield "4 urdf: a FIFO", model("fifo.dh", 'chain R { urdf: "fifo.urdf", base: "a", tip: "b"; }')
    yield "4 urdf: /proc/self/environ", model("proc.dh", 'chain R { urdf: "/proc/self/environ", base: "a", tip: "b"; }')
    rows = [f"q{k}, 0.{digits(80)}, 0.{digits(80)}, 0.{digits(80)};" for k in range(1, 13)]
    rows += [f"fixed: trans(0.{digits(90)}, 0, 0.{digits(90)});" for _ in range(12)]
    yield "5 twelve rows, 80 digits, twelve fixed", model("digits.dh", chain(rows, [f"q{k}" for k in range(1, 13)]))
    big_sum = " + ".join(f"{digits(60)}/{digits(60)}" for _ in range(10_000))
    yield "5 a 1.2 MB sum of fractions", model("sum.dh", chain([f"q1, {big_sum}, 1, 0;"], ["q1"]))
    rows = [f"q{k}, 0.{k}{digits(3)}, 0.{digits(4)}, pi/{k + 1};" for k in range(1, 13)]
    yield "5 twelve joints, short numbers", model("twelve.dh", chain(rows, [f"q{k}" for k in range(1, 13)]))
    for name in ["Sqrt", "LN", "p_i"]:
        yield f"6 parameter `{name}`", model(f"name{name}.dh", chain(["q1, 0, 1, pi/2;"], ["q1"], f"parameters {{ {name} = 2 }}"))
    yield "7 chain named Vec", model("vec.dh", chain(["q1, 0, 1, 0;"], ["q1"]).replace("chain Sweep", "chain Vec"))
    yield "7 joint named Ok", model("ok.dh", chain(["Ok, 0, 1, 0;"], ["Ok"]))
    yield "7 joint named x0", model("x0.dh", chain(["x0, 0, 1, 0;"], ["x0"]))
    for t4 in ["-0.7", "2.9"]:
        q = Q.replace("theta5=0.5", "theta5=-1.5707963267948966").replace("theta4=0.4", f"theta4={t4}")
        legs = json.loads(subprocess.run([HYBRID, "singular", "--q", q, "--json"], capture_output=True,
                                         text=True).stdout)["legs"]
        active = f"theta2=0.2,L2={legs['L2']!r},L3={legs['L3']!r},L4=60,L5={legs['L5']!r},L6={legs['L6']!r}"
        # no branch solved: theta4 is free there
        yield f"8 fk at theta5 = -pi/2, theta4 = {t4}", ["sh", "-c", f"'{HYBRID}' fk --active '{active}' --json | "
              "python3 -c 'import json,sys; v=json.load(sys.stdin); s=v[\"joint_solutions\"]; "
              "print(len(s), \"solved,\", len(v[\"failed_branches\"]), \"failed:\", "
              "sorted({f[\"reason\"] + \" \" + f[\"unknown\"] for f in v[\"failed_branches\"]})); sys.exit(len(s) > 0)'"]
    yield "9 fk, theta2 = 1e50", [HYBRID, "fk", "--active", ACTIVE.replace("theta2=1.0471975511965976", "theta2=1e50")]
    os.makedirs(path("paper/fig09_singularity_case1.png/inside"))
    yield "10 paper, a figure's name blocked", [HYBRID, "paper", "--out", path("paper")]
    lines = "\n".join(ACTIVE if k % 3 else "theta2=\udcff" for k in range(3000))
    write("batch.txt", lines.encode("utf-8", "surrogateescape") + b"\n" + b"x" * 2_000_000 + b"\n", "wb")
    yield "11 batch, 3,000 lines, 1,000 not UTF-8, one of 2 MB", [HYBRID, "fk", "--batch", path("batch.txt")]
    scaled = puma.replace("a2 = 0.4318, a3 = 0.0203, d3 = 0.15005, d4 = 0.4318",
                          "a2 = 4318000000000000, a3 = 203000000000000, d3 = 1500500000000000, d4 = 4318000000000000")
    yield "12 PUMA 560, lengths times 1e16", model("puma16.dh", scaled)
    yield "13 ik --orthonormalize, entries 1e99", [HYBRID, "ik", "--pose", "1e99,1,0,10,0,1e99,0,20,0,0,1e99,70", "--orthonormalize"]
    yield "14 urdf, twist pi*10^40 + 0.7", [HYBRID, "urdf", write("twist.dh", chain(["q1, 0, 1, pi*10^40 + 0.7;"], ["q1"]))]
    yield "15 mjcf --help > /dev/full", ["sh", "-c", f"'{HYBRID}' mjcf --help > /dev/full"]
    yield "15 singular --tol -.1", [HYBRID, "singular", "--q", Q, "--tol", "-.1"]


def main():
    worst = []
    for name, cmd in cases():
        run = subprocess.run(["/usr/bin/time", "-f", "%e %M", "timeout", "60"] + cmd,
                             capture_output=True, text=True, errors="replace", cwd=DIR)
        timing = run.stderr.strip().splitlines()[-1].split()
        seconds, mib = float(timing[0]), int(timing[1]) / 1024
        message = ([l for l in run.stderr.splitlines()[:-1] if l.strip()] or run.stdout.splitlines() or [""])[0]
        # a result (0) or a clear error (1, or 2 for clap's usage errors), in time and memory
        bad = seconds > 10 or mib > 1024 or run.returncode not in (0, 1, 2) or "panicked" in run.stderr
        worst.append(bad)
        print(f"{'FAIL' if bad else 'ok  '} {seconds:6.2f} s {mib:7.1f} MiB exit {run.returncode:3}  {name}: {message[:110]}")
    sys.exit(1 if any(worst) else 0)


main()

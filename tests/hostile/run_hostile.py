#!/usr/bin/env python3
"""The hostile-input suite (issue 32): runs every case of cases.tsv through the
mrmp CLI under a memory cap (1 GiB of address space) and a time cap (the
case's time_limit + 2 s, 7 s by default), and fails a case on a crash (a
signal, exit 134 or 139), a hang (past the time cap), exit 0 on invalid input,
a wrong exit code, a message that does not match the case's pattern, or a
solved plan that `mrmp validate` rejects. See README.md.

  run_hostile.py --mrmp build/client/mrmp [--class yaml] [--case ID]... [--work DIR]

Python 3 standard library only. Big and special files (FIFOs, 50 MB
scenarios, 100k-deep nesting, symbolic links) are generated under --work at
run time; nothing big is committed.
"""
import argparse
import json
import math
import os
import random
import re
import resource
import shutil
import signal
import struct
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
SOURCE = os.path.abspath(os.path.join(HERE, "..", ".."))
FILES = os.path.join(HERE, "files")
MEMORY_CAP = 1 << 30  # bytes of address space
DEFAULT_CAP_S = 7.0   # the default time_limit (5 s) + 2 s
OUTPUT_READ = 4 << 20  # bytes of each stream matched against the pattern


class Case:
    def __init__(self, fields, line):
        (self.id, self.cls, self.cmd, self.args, self.exit, self.pattern, self.daemon,
         self.note) = (fields + [""] * 8)[:8]
        self.line = line
        self.exits = {int(x) for x in self.exit.split(",")}
        self.regex = re.compile(self.pattern, re.M)


def load_cases(path):
    cases = []
    with open(path, encoding="utf-8") as f:
        for n, raw in enumerate(f, 1):
            raw = raw.rstrip("\n")
            if not raw or raw.startswith("#"):
                continue
            fields = raw.split("\t")
            if len(fields) < 7:
                raise SystemExit("%s:%d: expected at least 7 tab-separated fields" % (path, n))
            cases.append(Case(fields, n))
    return cases


# ------------------------------------------------------------------ generators
# Each returns the argument list that replaces its @gen: token. `d` is the
# case's own empty folder under --work.

BASE = open(os.path.join(FILES, "yaml", "yaml-base-ok.yaml"), encoding="utf-8").read()
PLAN_OK = os.path.join(FILES, "plan", "plan-ok.json")
BAY2 = os.path.join(FILES, "plan", "bay2.yaml")


def write(path, data):
    with open(path, "wb" if isinstance(data, bytes) else "w") as f:
        f.write(data)
    return path


def gen_fifo_scenario(d):
    p = os.path.join(d, "scenario.fifo")
    os.mkfifo(p)
    return [p]


def gen_dir_scenario(d):
    p = os.path.join(d, "scenario-dir.yaml")
    os.mkdir(p)
    return [p]


def gen_missing_scenario(d):
    return [os.path.join(d, "missing.yaml")]


def gen_symlink_zero(d):
    p = os.path.join(d, "zero.yaml")
    os.symlink("/dev/zero", p)
    return [p]


def gen_symlink_loop(d):
    a, b = os.path.join(d, "a.yaml"), os.path.join(d, "b.yaml")
    os.symlink(b, a)
    os.symlink(a, b)
    return [a]


def obstacles_scenario(d, count, name):
    rnd = random.Random(count)
    head = BASE.replace("  obstacles:\n", "  obstacles:\n", 1)
    at = head.index("robot_models:")
    lines = []
    for _ in range(count):
        lines.append("    - {shape: box, size: [0.01, 0.01, 0.01], pose: {xyz: [%.4f, %.4f, 0.95]}}\n"
                     % (rnd.uniform(0, 6), rnd.uniform(0, 4)))
    return [write(os.path.join(d, name), head[:at] + "".join(lines) + head[at:])]


def gen_big_obstacles(d):
    return obstacles_scenario(d, 700000, "big-700k.yaml")  # about 55 MB


def gen_obstacles_70k(d):
    return obstacles_scenario(d, 70000, "obstacles-70k.yaml")  # about 5.5 MB


def gen_padded_600k(d):
    pad = ("# " + "padding " * 12 + "\n") * 6000
    return [write(os.path.join(d, "padded.yaml"), pad + BASE)]


DEPTH = 100000


def gen_deep_yaml_seq(d):
    return [write(os.path.join(d, "deep-seq.yaml"),
                  "# 100k nested flow sequences\nx: " + "[" * DEPTH + "]" * DEPTH + "\n" + BASE)]


def gen_deep_yaml_map(d):
    return [write(os.path.join(d, "deep-map.yaml"),
                  "# 100k nested flow mappings\nx: " + "{a: " * DEPTH + "1" + "}" * DEPTH + "\n" + BASE)]


def gen_deep_yaml_start(d):
    text = BASE.replace("start: [0.5, 0.5]", "start: " + "[" * DEPTH + "0.5" + "]" * DEPTH)
    return [write(os.path.join(d, "deep-start.yaml"), text)]


def gen_deep_yaml_flow_map(d):
    return [write(os.path.join(d, "deep-block.yaml"),
                  "# 100k nested block sequences on one line\nx: \n  " + "- " * DEPTH + "1\n" + BASE)]


def gen_huge_scalar(d):
    return [write(os.path.join(d, "huge-scalar.yaml"),
                  BASE.replace("name: hostile-bay", "name: " + "h" * (20 << 20)))]


def gen_huge_key(d):
    return [write(os.path.join(d, "huge-key.yaml"), "k" * (1 << 20) + ": 1\n" + BASE)]


def gen_random_1mb(d):
    return [write(os.path.join(d, "random.yaml"), random.Random(1).randbytes(1 << 20))]


def gen_fifo_mesh(d):
    os.mkdir(os.path.join(d, "meshes"))
    os.mkfifo(os.path.join(d, "meshes", "fifo.stl"))
    text = BASE.replace("    - {shape: box, size: [1, 1, 1], pose: {xyz: [3, 2, 0.5]}}",
                        "    - {shape: mesh, file: meshes/fifo.stl, pose: {xyz: [3, 2, 0.5]}}")
    return [write(os.path.join(d, "fifo-mesh.yaml"), text)]


def gen_big_mesh(d):
    os.mkdir(os.path.join(d, "meshes"))
    tri = struct.pack("<12fH", 0, 0, 1, 0, 0, 0, 0.1, 0, 0, 0, 0.1, 0, 0)
    n = (20 << 20) // len(tri)
    write(os.path.join(d, "meshes", "big.stl"),
          b"big".ljust(80, b" ") + struct.pack("<I", n) + tri * n)
    text = BASE.replace("    - {shape: box, size: [1, 1, 1], pose: {xyz: [3, 2, 0.5]}}",
                        "    - {shape: mesh, file: meshes/big.stl, pose: {xyz: [3, 2, 0.5]}}")
    return [write(os.path.join(d, "big-mesh.yaml"), text)]


def gen_abs_mesh_remote(d):
    mesh = write(os.path.join(d, "cube.stl"),
                 open(os.path.join(FILES, "mesh", "meshes", "cube.stl")).read())
    text = BASE.replace("    - {shape: box, size: [1, 1, 1], pose: {xyz: [3, 2, 0.5]}}",
                        "    - {shape: mesh, file: %s, pose: {xyz: [3, 2, 0.5]}}" % mesh)
    return [write(os.path.join(d, "absolute-mesh.yaml"), text)]


def urdf_chain(n_joints, unused=0):
    out = ['<?xml version="1.0"?>\n<robot name="long">\n']
    out.append('<link name="base_link"/>\n')
    for i in range(n_joints):
        out.append('<link name="l%d"><collision><geometry><box size="0.01 0.01 0.01"/></geometry>'
                   '</collision></link>\n' % i)
    for i in range(n_joints):
        parent = "base_link" if i == 0 else "l%d" % (i - 1)
        out.append('<joint name="j%d" type="revolute"><parent link="%s"/><child link="l%d"/>'
                   '<origin xyz="0.0001 0 0.0001"/><axis xyz="0 0 1"/>'
                   '<limit lower="-1" upper="1" effort="1" velocity="1"/></joint>\n'
                   % (i, parent, i))
    for i in range(unused):
        out.append('<link name="u%d"/><joint name="ju%d" type="revolute"><parent link="base_link"/>'
                   '<child link="u%d"/><axis xyz="0 0 1"/>'
                   '<limit lower="-1" upper="1" effort="1" velocity="1"/></joint>\n' % (i, i, i))
    out.append("</robot>\n")
    return "".join(out)


def urdf_scenario(d, urdf, dof, tip):
    os.mkdir(os.path.join(d, "urdf"))
    write(os.path.join(d, "urdf", "arm.urdf"), urdf)
    zeros = "[" + ", ".join(["0"] * dof) + "]"
    goal = "[" + ", ".join(["0.001"] * dof) + "]"
    text = ("workspace:\n  name: hostile-cell\n  bounds: {min: [0, 0, 0], max: [6, 6, 2]}\n"
            "robot_models:\n  arm:\n    kind: serial_chain\n    urdf: urdf/arm.urdf\n"
            "    base_link: base_link\n    tip_link: %s\n"
            "agents:\n  - {id: arm-1, model: arm, base: {xyz: [3, 3, 0.5]}, start: %s, goal: %s}\n"
            "planner:\n  time_limit: 5\n" % (tip, zeros, goal))
    return [write(os.path.join(d, "urdf-chain.yaml"), text)]


def gen_urdf_10k(d):
    return urdf_scenario(d, urdf_chain(10000), 10000, "l9999")


def gen_urdf_10k_unused(d):
    return urdf_scenario(d, urdf_chain(2, unused=10000), 2, "l1")


def gen_deep_json(d):
    return [BAY2, write(os.path.join(d, "deep.json"), "[" * DEPTH + "]" * DEPTH)]


def gen_deep_json_stats(d):
    plan = json.load(open(PLAN_OK))
    text = json.dumps(plan)
    text = text[:-1] + ', "x-deep": ' + "[" * DEPTH + "]" * DEPTH + "}"
    return [BAY2, write(os.path.join(d, "deep-stats.json"), text)]


def gen_plan_50mb(d):
    text = open(PLAN_OK).read()
    at = text.index('"agents"')
    return [BAY2, write(os.path.join(d, "plan-50mb.json"), text[:at] + " " * (50 << 20) + text[at:])]


def gen_plan_200k(d):
    plan = json.load(open(PLAN_OK))
    wps, x, step, t = [], 0.5, 0.05, 0.0
    legs = 2 * 999 + 1
    for leg in range(legs):
        for k in range(100):
            wps.append({"t": round(t, 6), "q": [round(x, 6), 0.5]})
            x += step if leg % 2 == 0 else -step
            t += 0.1
    wps.append({"t": round(t, 6), "q": [5.5, 0.5]})
    plan["agents"][0]["waypoints"] = wps
    return [BAY2, write(os.path.join(d, "plan-200k.json"), json.dumps(plan))]


def gen_fifo_plan(d):
    p = os.path.join(d, "plan.fifo")
    os.mkfifo(p)
    return [BAY2, p]


def gen_dir_plan(d):
    p = os.path.join(d, "plan-dir.json")
    os.mkdir(p)
    return [BAY2, p]


GENERATORS = {name[4:].replace("_", "-"): fn for name, fn in globals().items()
              if name.startswith("gen_") and callable(fn)}


# ------------------------------------------------------------------ running

def limits():
    resource.setrlimit(resource.RLIMIT_AS, (MEMORY_CAP, MEMORY_CAP))
    resource.setrlimit(resource.RLIMIT_CORE, (0, 0))


def args_of(case, d):
    out = []
    prev = ""
    for tok in case.args.split():
        if prev.startswith("--"):
            out.append(tok)  # a flag's value, as written
        elif tok.startswith("@gen:"):
            name = tok[5:]
            if name not in GENERATORS:
                raise SystemExit("cases.tsv:%d: unknown generator %s" % (case.line, name))
            out += GENERATORS[name](d)
        elif tok.startswith("-") or os.path.isabs(tok):
            out.append(tok)
        else:
            out.append(os.path.join(FILES, tok))
        prev = tok
    return out


def time_cap(case, argv):
    """The case's time_limit + 2 s; 7 s when it has none in the request range."""
    limit = None
    if "--time-limit" in argv:
        try:
            limit = float(argv[argv.index("--time-limit") + 1])
        except (ValueError, IndexError):
            limit = None
    elif case.cmd.startswith("plan") and argv and os.path.isfile(argv[0]):
        try:
            with open(argv[0], "rb") as f:
                head = f.read(1 << 16).decode("utf-8", "replace")
            m = re.search(r"^\s*time_limit:\s*([-+0-9.eE]+)\s*$", head, re.M)
            if m:
                limit = float(m.group(1))
        except (OSError, ValueError):
            limit = None
    if limit is None or not math.isfinite(limit) or limit <= 0 or limit > 3600:
        return DEFAULT_CAP_S
    return min(limit, 60.0) + 2.0


def run(argv, cap, log_prefix, env):
    with open(log_prefix + ".out", "wb") as out, open(log_prefix + ".err", "wb") as err:
        start = time.monotonic()
        p = subprocess.Popen(argv, stdout=out, stderr=err, stdin=subprocess.DEVNULL,
                             preexec_fn=limits, start_new_session=True, env=env)
        try:
            rc = p.wait(timeout=cap)
            hung = False
        except subprocess.TimeoutExpired:
            os.killpg(p.pid, signal.SIGKILL)
            rc = p.wait()
            hung = True
        elapsed = time.monotonic() - start
    text = ""
    for suffix in (".out", ".err"):
        with open(log_prefix + suffix, "rb") as f:
            text += f.read(OUTPUT_READ).decode("utf-8", "replace")
    return rc, hung, elapsed, text


def excerpt(text):
    lines = [l.strip() for l in text.splitlines() if l.strip()]
    # The most telling line: an error line, else the first line.
    for l in lines:
        if re.search(r"(error|VIOLATION|: \(|\.yaml|\.json|internal_error|terminate|what\(\))", l):
            return l[:160]
    return lines[0][:160] if lines else ""


def run_case(case, mrmp, work, env):
    d = os.path.join(work, case.id)
    shutil.rmtree(d, ignore_errors=True)
    os.makedirs(d)
    argv_args = args_of(case, d)
    plan_out = os.path.join(d, "plan.json")
    if case.cmd == "plan":
        argv = [mrmp, "plan"] + argv_args + ["--local", "--no-progress"]
        if "--out" not in argv_args:
            argv += ["--out", plan_out]
    elif case.cmd == "plan-remote":
        argv = [mrmp, "plan"] + argv_args + ["--server-timeout", "1", "--no-progress"]
    elif case.cmd == "validate":
        argv = [mrmp, "validate"] + argv_args
    else:
        raise SystemExit("cases.tsv:%d: unknown command %s" % (case.line, case.cmd))
    cap = time_cap(case, argv_args)
    rc, hung, elapsed, text = run(argv, cap, os.path.join(d, "run"), env)
    result = {"id": case.id, "class": case.cls, "expected": case.exit, "elapsed": elapsed,
              "argv": argv, "cap": cap}
    if hung:
        result.update(got="hang", verdict="HANG", detail="killed after %.0f s" % cap)
    elif rc < 0 or rc in (134, 139):
        sig = -rc if rc < 0 else rc - 128
        result.update(got="signal %d" % sig, verdict="CRASH", detail=excerpt(text))
    elif rc not in case.exits:
        result.update(got=str(rc), verdict="ACCEPTED" if rc == 0 else "EXIT", detail=excerpt(text))
    elif not case.regex.search(text):
        result.update(got=str(rc), verdict="MESSAGE", detail=excerpt(text))
    else:
        result.update(got=str(rc), verdict="PASS", detail=excerpt(text))
    # A plan written as solved must pass the independent validator.
    if result["verdict"] == "PASS" and case.cmd == "plan" and rc == 0 and os.path.exists(plan_out):
        vargv = [mrmp, "validate", argv_args[0], plan_out]
        vrc, vhung, _, vtext = run(vargv, DEFAULT_CAP_S + 10, os.path.join(d, "validate"), env)
        if vhung or vrc != 0:
            result.update(verdict="BADPLAN",
                          detail="mrmp validate: " + ("hang" if vhung else "exit %d: " % vrc)
                          + excerpt(vtext))
    return result


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    ap.add_argument("--mrmp", required=True, help="the mrmp CLI")
    ap.add_argument("--cases", default=os.path.join(HERE, "cases.tsv"))
    ap.add_argument("--class", dest="classes", action="append", default=[],
                    help="run only this class (repeatable)")
    ap.add_argument("--case", dest="ids", action="append", default=[],
                    help="run only this case id (repeatable)")
    ap.add_argument("--work", default=os.path.join(os.getcwd(), "hostile-work"),
                    help="where generated files, logs and plans go")
    ap.add_argument("--list", action="store_true", help="list the cases and exit")
    ap.add_argument("--results", help="write the results as JSON lines here")
    args = ap.parse_args()

    cases = load_cases(args.cases)
    if args.classes:
        cases = [c for c in cases if c.cls in args.classes]
    if args.ids:
        cases = [c for c in cases if c.id in args.ids]
    if args.list:
        for c in cases:
            print("%-28s %-9s %-12s exit %-6s %s" % (c.id, c.cls, c.cmd, c.exit, c.pattern))
        print("%d cases" % len(cases))
        return 0
    if not cases:
        print("run_hostile.py: no case selected", file=sys.stderr)
        return 2
    mrmp = os.path.abspath(args.mrmp)
    work = os.path.abspath(args.work)
    os.makedirs(work, exist_ok=True)
    env = dict(os.environ)
    # Only `plan-remote` cases touch DDS, and they fail before any traffic;
    # still, everything stays on loopback, in a domain and tag of our own.
    env["CYCLONEDDS_URI"] = "file://" + os.path.join(SOURCE, "deploy", "cyclonedds-loopback.xml")
    env.setdefault("MRMP_DDS_DOMAIN", "232")
    env["MRMP_DDS_TAG"] = "hostile_%d" % os.getpid()

    results = []
    fmt = "%-28s %-9s %-8s %-10s %-9s %s"
    print(fmt % ("case", "class", "expected", "got", "verdict", "message"))
    for c in cases:
        r = run_case(c, mrmp, work, env)
        results.append(r)
        print(fmt % (r["id"], r["class"], r["expected"], r["got"], r["verdict"], r["detail"][:110]),
              flush=True)
    if args.results:
        with open(args.results, "w") as f:
            for r in results:
                f.write(json.dumps(r) + "\n")

    print()
    by_class = {}
    for r in results:
        s = by_class.setdefault(r["class"], {"cases": 0, "pass": 0})
        s["cases"] += 1
        s["pass"] += r["verdict"] == "PASS"
    print("%-10s %6s %6s %6s" % ("class", "cases", "pass", "fail"))
    for cls, s in by_class.items():
        print("%-10s %6d %6d %6d" % (cls, s["cases"], s["pass"], s["cases"] - s["pass"]))
    failed = [r for r in results if r["verdict"] != "PASS"]
    verdicts = {}
    for r in failed:
        verdicts[r["verdict"]] = verdicts.get(r["verdict"], 0) + 1
    print("%-10s %6d %6d %6d   %s" % ("total", len(results), len(results) - len(failed), len(failed),
                                      " ".join("%s %d" % kv for kv in sorted(verdicts.items()))))
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())

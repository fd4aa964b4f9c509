#!/usr/bin/env python3
"""limbkin (Rust) vs Pinocchio (C++) in one run: `make bench-cpp`.

Builds benches/cpp/timings.cpp against the headers and shared libraries that `pip install pin`
ships (its `cmeel.prefix`; Eigen and the URDF headers from `pip install cmeel-eigen
cmeel-urdfdom-headers`, or Debian's libeigen3-dev / liburdfdom-headers-dev), builds the Rust
twin (`cargo build --release -p limbkin-benches --bin timings`), checks once that both compute
the same thing on the same states (every algorithm, 1e-9), then runs both side by side on
each robot and prints one Markdown table with the ratio limbkin / Pinocchio (target <= 0.5).

Both programs stay loaded (`--serve`) and time each algorithm in alternating bursts of
1,000 states (limbkin, Pinocchio, Pinocchio, limbkin, ...), 5 passes over the 100,000
states: a shared VM's speed drifts by 2x over tenths of a second, and a whole-program run
of each side seconds apart lets that drift into the ratio. The ratio printed is the median
of the two bursts' ratios over all pairs, with its middle half.

    .venv/bin/python benches/cpp/compare.py [--rounds 5] [--states 100000] [--burst 1000]
        [--json PATH]

Both programs are release builds for generic x86-64 (no -march=native: the prebuilt
Pinocchio libraries use Eigen's 16-byte alignment and crash with AVX code built here).
Exits 0 with a message when pin is not installed.
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import re
import shlex
import shutil
import statistics
import subprocess
import sys
import sysconfig
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
SRC = ROOT / "benches" / "cpp" / "timings.cpp"
OUT_DIR = ROOT / "target" / "bench-cpp"
CPP_BIN = OUT_DIR / "timings"
RUST_BIN = ROOT / "target" / "release" / "timings"

# (robot, URDF path under example-robot-data's robots/, tip, base)
ROBOTS = [
    ("UR5", "ur_description/urdf/ur5_robot.urdf", "ee_link", None),
    ("Panda arm", "panda_description/urdf/panda.urdf", "panda_hand", "panda_link0"),
    ("xArm7", "xarm_description/urdf/xarm7.urdf", "link_eef", None),
]
# table rows: (label, Pinocchio's line, limbkin's line)
ROWS = [
    ("fk", "fk", "fk"),
    ("jacobian", "jacobian", "jacobian"),
    ("jacobian_dot", "jacobian_dot", "jacobian_dot"),
    ("rnea", "rnea", "rnea"),
    ("gravity", "gravity", "gravity"),
    ("crba", "crba", "crba"),
    ("crba (Pinocchio WORLD)", "crba_world", "crba"),
    ("aba", "aba", "aba"),
    ("aba (Pinocchio WORLD)", "aba_world", "aba"),
    ("minv", "minv", "minv"),
    ("coriolis", "coriolis", "coriolis"),
]
# what the C++ macros of pinocchio::pinocchio_parsers / _headers are (lib/cmake/pinocchio)
DEFINES = [
    "-DPINOCCHIO_ENABLE_TEMPLATE_INSTANTIATION",
    "-DPINOCCHIO_WITH_URDFDOM",
    "-DBOOST_MPL_LIMIT_LIST_SIZE=30",
    "-DBOOST_MPL_LIMIT_VECTOR_SIZE=30",
    "-DBOOST_MPL_CFG_NO_PREPROCESSED_HEADERS",
    "-DBOOST_FUSION_INVOKE_MAX_ARITY=12",
]
CXXFLAGS = ["-O3", "-DNDEBUG", "-std=c++17", "-march=x86-64", "-mtune=generic"]
TOLERANCE = 1e-9


def log(msg: str) -> None:
    print(msg, file=sys.stderr, flush=True)


def cmeel_prefix() -> Path | None:
    """The `cmeel.prefix` of the pin wheel (env PIN_PREFIX overrides)."""
    if os.environ.get("PIN_PREFIX"):
        candidates = [Path(os.environ["PIN_PREFIX"])]
    else:
        dirs = [sysconfig.get_paths()["purelib"], sysconfig.get_paths()["platlib"], *sys.path]
        candidates = [Path(d) / "cmeel.prefix" for d in dirs]
    for p in candidates:
        if (p / "include" / "pinocchio").is_dir() and (p / "lib").is_dir():
            return p
    return None


def first_dir(candidates: list[Path], marker: str) -> Path | None:
    return next((c for c in candidates if (c / marker).exists()), None)


def pc_version(pc: Path) -> tuple[int, int, int] | None:
    """`Version: X.Y.Z` of a pkg-config file."""
    try:
        m = re.search(r"^Version:\s*(\d+)\.(\d+)\.(\d+)", pc.read_text(), re.M)
    except OSError:
        return None
    return (int(m.group(1)), int(m.group(2)), int(m.group(3))) if m else None


def pinocchio_urdfdom_version(prefix: Path) -> tuple[int, int, int] | None:
    """The urdfdom_headers version Pinocchio was built against (its CMake targets)."""
    try:
        text = (prefix / "lib" / "cmake" / "pinocchio" / "pinocchioTargets.cmake").read_text()
    except OSError:
        return None
    v = [
        re.search(rf"PINOCCHIO_URDFDOM_HEADERS_{p}_VERSION=(\d+)", text)
        for p in ("MAJOR", "MINOR", "PATCH")
    ]
    return (int(v[0][1]), int(v[1][1]), int(v[2][1])) if all(v) else None  # type: ignore[index]


def build_cpp(prefix: Path) -> bool:
    inc, lib = prefix / "include", prefix / "lib"
    # Eigen and the URDF headers: pip's cmeel-eigen / cmeel-urdfdom-headers (the versions
    # Pinocchio was built with), else Debian's libeigen3-dev / liburdfdom-headers-dev
    eigen = first_dir([inc / "eigen3", inc, Path("/usr/include/eigen3")], "Eigen/Core")
    urdf_h = first_dir([inc / "urdfdom_headers", inc, Path("/usr/include")], "urdf_model/model.h")
    missing = []
    if eigen is None:
        missing.append("Eigen (pip install cmeel-eigen, or apt-get install libeigen3-dev)")
    if urdf_h is None:
        missing.append(
            "the URDF headers urdf_model/*.h (pip install cmeel-urdfdom-headers, or "
            "apt-get install liburdfdom-headers-dev)"
        )
    if missing:
        log("bench-cpp: cannot build the C++ timings: missing " + "; ".join(missing))
        return False
    assert eigen is not None and urdf_h is not None
    system = urdf_h == Path("/usr/include")
    pc = (
        Path("/usr/share/pkgconfig/urdfdom_headers.pc")
        if system
        else lib / "pkgconfig" / "urdfdom_headers.pc"
    )
    major, minor, patch = pc_version(pc) or pinocchio_urdfdom_version(prefix) or (1, 0, 0)
    built = pinocchio_urdfdom_version(prefix)
    if built and built[0] != major:
        log(
            f"bench-cpp: note: URDF headers {major}.{minor}.{patch} from {urdf_h}, Pinocchio was "
            f"built with {'.'.join(map(str, built))} (pip install cmeel-urdfdom-headers matches)"
        )
    includes = []
    for d in [inc, eigen, urdf_h, inc / "urdfdom"]:
        # never -isystem /usr/include: it breaks libstdc++'s #include_next
        if d.is_dir() and d != Path("/usr/include") and f"-isystem{d}" not in includes:
            includes.append(f"-isystem{d}")
    cxx = os.environ.get("CXX", "g++")
    if shutil.which(cxx) is None:
        log(f"bench-cpp: cannot build the C++ timings: no C++ compiler {cxx!r} (set CXX)")
        return False
    cmd = [
        "nice", cxx, *CXXFLAGS, *DEFINES,
        f"-DPINOCCHIO_URDFDOM_HEADERS_MAJOR_VERSION={major}",
        f"-DPINOCCHIO_URDFDOM_HEADERS_MINOR_VERSION={minor}",
        f"-DPINOCCHIO_URDFDOM_HEADERS_PATCH_VERSION={patch}",
        *includes, str(SRC), "-o", str(CPP_BIN),
        f"-L{lib}", f"-Wl,-rpath,{lib}", "-lpinocchio_parsers", "-lpinocchio_default",
    ]  # fmt: skip
    stamp = OUT_DIR / "timings.cmd"
    line = shlex.join(cmd)
    if (
        CPP_BIN.exists()
        and CPP_BIN.stat().st_mtime >= SRC.stat().st_mtime
        and stamp.exists()
        and stamp.read_text() == line
    ):
        log(f"bench-cpp: {CPP_BIN.relative_to(ROOT)} is up to date")
        return True
    OUT_DIR.mkdir(parents=True, exist_ok=True)
    log("bench-cpp: building the C++ timings (about 2 minutes):\n  " + line)
    subprocess.run(cmd, check=True)
    stamp.write_text(line)
    return True


def build_rust() -> None:
    cmd = ["nice", "cargo", "build", "--release", "-q", "-p", "limbkin-benches", "--bin", "timings"]
    log("bench-cpp: " + shlex.join(cmd[1:]))
    subprocess.run(cmd, check=True, cwd=ROOT)


def robots_dir(prefix: Path) -> Path:
    try:  # example-robot-data < 5 ships a Python module with the path
        from example_robot_data.path import EXAMPLE_ROBOT_DATA_MODEL_DIR  # type: ignore

        return Path(EXAMPLE_ROBOT_DATA_MODEL_DIR)
    except ImportError:
        return prefix / "share" / "example-robot-data" / "robots"


def args_for(urdf: Path, tip: str, base: str | None) -> list[str]:
    return [str(urdf), tip] + ([base] if base else [])


def run(binary: Path, args: list[str]) -> str:
    return subprocess.run([str(binary), *args], check=True, capture_output=True, text=True).stdout


class Server:
    """One timing program in `--serve` mode: `time(NAME, K0, COUNT)` is its mean µs per call
    of NAME over COUNT states from K0. Both programs run on the same CPU (`cpu`): when each
    burst wakes the other program on another vCPU, the vCPUs idle between bursts and the
    bursts' times scatter over ±30 % (seen here); on one CPU the middle half of the ratios
    is a few per cent wide."""

    def __init__(self, binary: Path, args: list[str], cpu: int | None) -> None:
        def pin() -> None:
            if cpu is not None:
                os.sched_setaffinity(0, {cpu})

        self.proc = subprocess.Popen(
            [str(binary), *args],
            stdin=subprocess.PIPE,
            stdout=subprocess.PIPE,
            text=True,
            preexec_fn=pin,
        )

    def time(self, name: str, k0: int, count: int) -> float:
        assert self.proc.stdin is not None and self.proc.stdout is not None
        self.proc.stdin.write(f"{name} {k0} {count}\n")
        self.proc.stdin.flush()
        reply = self.proc.stdout.readline()
        try:
            return float(reply)
        except ValueError:
            raise RuntimeError(f"{self.proc.args[0]}: {name} {k0} {count}: {reply!r}") from None

    def close(self) -> None:
        if self.proc.stdin:
            self.proc.stdin.close()
        self.proc.wait(timeout=30)


def parse_check(out: str) -> dict[tuple[int, str], list[float]]:
    vals = {}
    for line in out.splitlines():
        parts = line.split()
        if parts[0] == "check":
            vals[(int(parts[1]), parts[2])] = [float(x) for x in parts[3:]]
    return vals


def check(robot: str, args: list[str], k: int) -> bool:
    """Both programs on the first k states: every algorithm agrees to TOLERANCE (relative to
    the output's largest entry when that exceeds 1)."""
    c = parse_check(run(CPP_BIN, args + ["--check", str(k)]))
    r = parse_check(run(RUST_BIN, args + ["--check", str(k)]))
    ok = True
    worst: dict[str, float] = {}
    for label, cname, rname in ROWS:
        for s in range(k):
            a, b = c.get((s, cname)), r.get((s, rname))
            if a is None or b is None or len(a) != len(b):
                log(f"bench-cpp: {robot} {label}: missing or different sizes")
                ok = False
                continue
            scale = max(1.0, max(abs(x) for x in a))
            err = max(abs(x - y) for x, y in zip(a, b)) / scale
            worst[label] = max(worst.get(label, 0.0), err)
    bad = {n: e for n, e in worst.items() if e > TOLERANCE}
    summary = ", ".join(f"{n} {e:.1e}" for n, e in worst.items())
    log(f"bench-cpp: {robot}: limbkin vs Pinocchio on {k} states, max deviation: {summary}")
    if bad:
        log(f"bench-cpp: {robot}: outputs differ beyond {TOLERANCE:g}: {sorted(bad)}")
        ok = False
    return ok


def cpu_name() -> str:
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or "unknown CPU"


def loadavg() -> str:
    try:
        return " ".join(f"{x:.2f}" for x in os.getloadavg())
    except OSError:
        return "n/a"


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--rounds", type=int, default=5, help="passes over the states")
    ap.add_argument("--states", type=int, default=100_000, help="random states per program")
    ap.add_argument("--burst", type=int, default=1000, help="states per timed burst")
    ap.add_argument("--cpu", type=int, help="the CPU both programs run on (default: the last)")
    ap.add_argument("--check-states", type=int, default=5, help="states for the agreement check")
    ap.add_argument("--json", type=Path, help="also write the medians and all bursts here")
    opt = ap.parse_args()

    prefix = cmeel_prefix()
    if prefix is None:
        print(
            "bench-cpp: skipped: pin's cmeel.prefix (Pinocchio's headers and libraries) was not "
            "found; install it with `pip install pin` (make .venv/.test-deps) or set PIN_PREFIX"
        )
        return 0
    if not build_cpp(prefix):
        return 1
    build_rust()

    robots = []
    rdir = robots_dir(prefix)
    for name, rel, tip, base in ROBOTS:
        urdf = rdir / rel
        if not urdf.exists():
            log(f"bench-cpp: {name}: {urdf} not found (pip install example-robot-data)")
            return 1
        robots.append((name, args_for(urdf, tip, base) + ["--states", str(opt.states)]))

    for name, args in robots:
        if not check(name, args[:-2], opt.check_states):
            log("bench-cpp: the programs do not compute the same thing; timings not compared")
            return 1

    load_before = loadavg()
    # (robot, label) -> side -> burst times; and the ratio of each pair of bursts
    bursts: dict[str, dict[str, dict[str, list[float]]]] = {
        n: {"pinocchio": {}, "limbkin": {}, "ratio": {}} for n, _ in robots
    }
    per_round = max(1, opt.states // opt.burst)
    cpu = opt.cpu
    if cpu is None and hasattr(os, "sched_getaffinity"):
        cpu = max(os.sched_getaffinity(0))  # both programs on the same (last) CPU
    t0 = time.time()
    # every robot's pair of programs loaded at once; then round by round, burst by burst,
    # every robot and every algorithm in turn: a slow phase of the machine (seen here: 2x
    # over tenths of a second, and worse for dense floating-point code than for Pinocchio's)
    # then falls on a few bursts of each row, not on all bursts of one row
    servers = {
        name: {
            "pinocchio": Server(CPP_BIN, args + ["--serve"], cpu),
            "limbkin": Server(RUST_BIN, args + ["--serve"], cpu),
        }
        for name, args in robots
    }
    try:
        for name, _ in robots:  # warm-up: one pass over 1,000 states each
            for label, cname, rname in ROWS:
                alg = {"pinocchio": cname, "limbkin": rname}
                for side, srv in servers[name].items():
                    srv.time(alg[side], 0, min(opt.states, 1000))
        pair = 0
        for r in range(opt.rounds):
            for b in range(per_round):
                k0 = b * opt.burst
                for name, _ in robots:
                    d = bursts[name]
                    for label, cname, rname in ROWS:
                        alg = {"pinocchio": cname, "limbkin": rname}
                        order = ["pinocchio", "limbkin"]
                        if pair % 2:
                            order.reverse()  # alternate who goes first
                        pair += 1
                        t = {side: servers[name][side].time(alg[side], k0, opt.burst)
                             for side in order}  # fmt: skip
                        for side in order:
                            d[side].setdefault(label, []).append(t[side])
                        d["ratio"].setdefault(label, []).append(t["limbkin"] / t["pinocchio"])
            log(f"bench-cpp: round {r + 1}/{opt.rounds} done ({time.time() - t0:.0f} s)")
    finally:
        for pairs in servers.values():
            for srv in pairs.values():
                srv.close()
    load_after = loadavg()

    print()
    print(
        f"limbkin (Rust) vs Pinocchio {pin_version(prefix)} (C++), µs per call: {opt.rounds} "
        f"rounds over {opt.states:,} random states in [-1, 1], in alternating bursts of "
        f"{opt.burst:,} states (limbkin, Pinocchio, Pinocchio, limbkin, ...); medians over the "
        f"bursts, and the ratio is the median of the ratios of the two bursts of each pair; both "
        f"programs on CPU {cpu}; "
        f"{cpu_name()}, {os.cpu_count()} cores; load average {load_before} before, "
        f"{load_after} after"
    )
    print()
    print(
        "| robot | algorithm | Pinocchio µs | limbkin µs | limbkin / Pinocchio "
        "| middle half of the ratios | ≤ 0.5 |"
    )
    print("|---|---|---:|---:|---:|---:|:-:|")
    table = []
    for name, _ in robots:
        d = bursts[name]
        for label, _c, _r in ROWS:
            p = statistics.median(d["pinocchio"][label])
            lk = statistics.median(d["limbkin"][label])
            qs = statistics.quantiles(d["ratio"][label], n=4)
            ratio = statistics.median(d["ratio"][label])
            table.append({"robot": name, "algorithm": label, "pinocchio_us": p,
                          "limbkin_us": lk, "ratio": ratio,
                          "ratio_quartiles": [qs[0], qs[2]]})  # fmt: skip
            mark = "✓" if ratio <= 0.5 else "✗"
            print(
                f"| {name} | {label} | {p:.4f} | {lk:.4f} | {ratio:.3f} "
                f"| {qs[0]:.3f}–{qs[2]:.3f} | {mark} |"
            )
    print()
    print(
        "Pinocchio's crba and computeMinverse fill the upper triangle only; the timing includes "
        "copying it to the lower one, since limbkin returns the full matrix. Rows marked "
        "WORLD time Pinocchio with Convention::WORLD against the same limbkin call."
    )
    if opt.json:
        opt.json.parent.mkdir(parents=True, exist_ok=True)
        opt.json.write_text(
            json.dumps(
                {
                    "date": time.strftime("%Y-%m-%d %H:%M:%S"),
                    "cpu": cpu_name(),
                    "cores": os.cpu_count(),
                    "loadavg_before": load_before,
                    "loadavg_after": load_after,
                    "rounds": opt.rounds,
                    "states": opt.states,
                    "burst": opt.burst,
                    "cxxflags": CXXFLAGS,
                    "table": table,
                    "bursts": bursts,
                },
                indent=1,
            )
        )
    return 0


def pin_version(prefix: Path) -> str:
    try:
        text = (prefix / "include" / "pinocchio" / "config.hpp").read_text()
    except OSError:
        return ""
    m = re.search(r'#\s*define\s+PINOCCHIO_VERSION\s+"([^"]+)"', text)
    return m.group(1) if m else ""


if __name__ == "__main__":
    sys.exit(main())

#!/usr/bin/env bash
# course2d speed: this tree's clamber against a baseline binary, run back to back.
#   bench/course2d_speed.sh BASELINE_CLAMBER [SEEDS] [SCENE.json]
# defaults: 6 seeds, meshes/course2d/scene.json. Per seed both binaries plan (their order
# alternates, so a change of machine load falls on both) with a 60 s limit; reports user CPU
# seconds and report.json's plan_seconds (medians, and their ratio), and whether motion.json,
# motion.bvh and report.json (without plan_seconds and field.build_seconds) are byte-identical.
# CALLGRIND=N also counts instructions (valgrind --tool=callgrind, about 60x slower, run with
# a limit that the slow-down cannot reach) for seeds 1..N: a figure load does not move.
set -uo pipefail
cd "$(dirname "$0")/.."
baseline=${1:?usage: bench/course2d_speed.sh BASELINE_CLAMBER [SEEDS] [SCENE.json]}
seeds=${2:-6}
scene=${3:-meshes/course2d/scene.json}
current=build/tools/clamber
[ -x "$current" ] || { echo "build first: tools/test or cmake --build build" >&2; exit 2; }
[ -x "$baseline" ] || { echo "baseline $baseline is not an executable" >&2; exit 2; }
if [ "${CALLGRIND:-0}" -gt 0 ] && ! command -v valgrind >/dev/null; then
  echo "CALLGRIND needs valgrind (tools/setup installs it)" >&2
  exit 2
fi
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
echo "$(date -u '+%Y-%m-%d %H:%M UTC'), load average $(cut -d' ' -f1-3 /proc/loadavg); $scene, $seeds seeds"
python3 - "$baseline" "$current" "$seeds" "$scene" "$out" "${CALLGRIND:-0}" <<'EOF'
import hashlib, json, os, re, statistics, subprocess, sys
baseline, current, seeds, scene, out, callgrind = sys.argv[1], sys.argv[2], int(sys.argv[3]), sys.argv[4], sys.argv[5], int(sys.argv[6])
binaries = {"baseline": baseline, "current": current}

def plan(binary, seed, folder, limit="60", prefix=()):
    """Runs one plan; returns (exit status, user CPU seconds of the process and its children)."""
    pid = os.fork()
    if pid == 0:
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, 1)
        os.dup2(devnull, 2)
        args = [*prefix, binary, "plan", scene, "-o", folder, "--seed", str(seed), "--time-limit", limit, "--quiet", "--no-viewer"]
        os.execvp(args[0], args)
    _, status, usage = os.wait4(pid, 0)
    return os.waitstatus_to_exitcode(status), usage.ru_utime

def digest(folder):
    """What must be byte-identical: the motion files, and the report without its times."""
    parts = []
    for name in ("motion.json", "motion.bvh"):
        path = os.path.join(folder, name)
        parts.append(hashlib.md5(open(path, "rb").read()).hexdigest() if os.path.exists(path) else "-")
    try:
        report = json.load(open(os.path.join(folder, "report.json")))
        report.pop("plan_seconds", None)
        report.get("field", {}).pop("build_seconds", None)
        parts.append(hashlib.md5(json.dumps(report, sort_keys=True).encode()).hexdigest())
    except (OSError, ValueError):
        parts.append("-")
    return parts

def plan_seconds(folder):
    try:
        return json.load(open(os.path.join(folder, "report.json")))["plan_seconds"]
    except (OSError, ValueError, KeyError):
        return float("nan")

cpu = {k: [] for k in binaries}
wall = {k: [] for k in binaries}
identical = 0
for seed in range(1, seeds + 1):
    order = ["baseline", "current"] if seed % 2 else ["current", "baseline"]
    row = {}
    for which in order:
        folder = os.path.join(out, f"{which}-{seed}")
        status, user = plan(binaries[which], seed, folder)
        row[which] = (status, user, plan_seconds(folder), digest(folder))
        cpu[which].append(user)
        wall[which].append(row[which][2])
    same = row["baseline"][3] == row["current"][3] and row["baseline"][0] == row["current"][0]
    identical += same
    print("seed %2d  exit %d/%d  user CPU %5.2f / %5.2f s  plan_seconds %5.2f / %5.2f  outputs %s" % (
        seed, row["baseline"][0], row["current"][0], row["baseline"][1], row["current"][1],
        row["baseline"][2], row["current"][2], "identical" if same else "DIFFER"))
for label, values in (("user CPU", cpu), ("plan_seconds", wall)):
    b, c = statistics.median(values["baseline"]), statistics.median(values["current"])
    print("median %s: baseline %.3f s, current %.3f s, ratio %.3f" % (label, b, c, c / b))
print("outputs identical on %d of %d seeds" % (identical, seeds))

for seed in range(1, callgrind + 1):
    counts = {}
    for which in ("baseline", "current"):
        trace = os.path.join(out, f"callgrind-{which}-{seed}")
        log = trace + ".log"
        plan(binaries[which], seed, os.path.join(out, f"cg-{which}-{seed}"), limit="100000",
             prefix=("valgrind", "--tool=callgrind", "--callgrind-out-file=" + trace, "--log-file=" + log))
        found = re.search(r"Collected : (\d+)", open(log).read())
        counts[which] = int(found.group(1)) if found else float("nan")
    print("seed %d instructions: baseline %.3f G, current %.3f G, ratio %.3f" % (
        seed, counts["baseline"] / 1e9, counts["current"] / 1e9, counts["current"] / counts["baseline"]))
EOF
echo "load average at the end $(cut -d' ' -f1-3 /proc/loadavg)"

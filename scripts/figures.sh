#!/usr/bin/env bash
# Regenerates every headline safety figure of README.md and docs/safety.md into one markdown table
# (docs/figures/headline.md): the guidance alone and with the supervisor, both plants, the paper and the
# wide protocol, and the person who reacts 0.2 s late with the supervisor's correction felt or not.
# Outside CI: the full set takes about 45 minutes on 2 cores (its trials 4686 s on the threads, 2026-12-22).
#
#   scripts/figures.sh [--quick] [--table-only] [--conav PATH] [--out DIR] [--table FILE] [--readme FILE]
#                      [--safety FILE]
#
# The table goes to --table (docs/figures/headline.md) and between docs/safety.md's "figures.sh: table begin"
# and "... end" markers (--safety FILE); README.md's rows between its "figures.sh: begin" and "figures.sh: end"
# markers are rewritten from the same summaries (--readme FILE).
#
# --quick: 1000 paper-protocol trials per plant instead of 10,000, and 200 instead of 1000 for the wide
# protocol on MuJoCo and for the late person (the table says which sizes it ran).
# Each cell is a `conav batch --resume`: run it again after Ctrl-C (or a crash) and it keeps the finished
# trials and cells. --table-only writes the table from the cells there are, the others marked "not run".
set -euo pipefail

here="$(cd "$(dirname "$0")/.." && pwd)"
conav="$here/build/src/apps/conav"
out="$here/out/figures"
table="$here/docs/figures/headline.md"
readme="$here/README.md"
safety="$here/docs/safety.md"
quick=0
table_only=0
while [[ $# -gt 0 ]]; do
  case "$1" in
    --quick) quick=1 ;;
    --table-only) table_only=1 ;;
    --conav) conav="$2"; shift ;;
    --out) out="$2"; shift ;;
    --table) table="$2"; shift ;;
    --readme) readme="$2"; shift ;;
    --safety) safety="$2"; shift ;;
    -h|--help) sed -n '2,18p' "$0"; exit 0 ;;
    *) echo "figures.sh: unknown argument '$1' (see --help)" >&2; exit 2 ;;
  esac
  shift
done
[[ -x "$conav" ]] || { echo "figures.sh: no conav binary at '$conav' (build it, or pass --conav PATH)" >&2; exit 2; }

config="$here/configs/paper.yaml"
paper_n=10000; wide_k=1000; wide_m=1000; late_n=1000
if [[ $quick == 1 ]]; then paper_n=1000; wide_m=200; late_n=200; fi
off="--set supervisor.mode=off"
late="--operator stylus --set stylus.reaction_delay=0.2"
chan="--set guidance.fc_merge_channel=0.512"  # narrow channels closed unless the path leads through (docs/safety.md)
mkdir -p "$out" "$(dirname "$table")"

# name | label | plant | trials | extra arguments
cells=(
  "paper-k-sup|paper protocol, guidance + supervisor|kinematic|$paper_n|"
  "paper-k-off|paper protocol, guidance alone|kinematic|$paper_n|$off"
  "paper-m-sup|paper protocol, guidance + supervisor|mujoco|$paper_n|"
  "paper-m-off|paper protocol, guidance alone|mujoco|$paper_n|$off"
  "wide-k-sup|wide protocol, guidance + supervisor|kinematic|$wide_k|--protocol wide"
  "wide-k-off|wide protocol, guidance alone|kinematic|$wide_k|--protocol wide $off"
  "wide-m-sup|wide protocol, guidance + supervisor|mujoco|$wide_m|--protocol wide"
  "wide-m-off|wide protocol, guidance alone|mujoco|$wide_m|--protocol wide $off"
  "late-k-none|stylus 0.2 s late, supervisor, feedback none|kinematic|$late_n|$late"
  "late-k-felt|stylus 0.2 s late, supervisor, feedback felt|kinematic|$late_n|$late --set supervisor.feedback=felt"
  "late-k-off|stylus 0.2 s late, guidance alone|kinematic|$late_n|$late $off"
  "late-m-none|stylus 0.2 s late, supervisor, feedback none|mujoco|$late_n|$late"
  "late-m-felt|stylus 0.2 s late, supervisor, feedback felt|mujoco|$late_n|$late --set supervisor.feedback=felt"
  "late-m-off|stylus 0.2 s late, guidance alone|mujoco|$late_n|$late $off"
  "wide-k-chan|wide protocol, guidance alone, guidance.fc_merge_channel=0.512|kinematic|$wide_k|--protocol wide $off $chan"
  "wide-m-chan|wide protocol, guidance alone, guidance.fc_merge_channel=0.512|mujoco|$wide_m|--protocol wide $off $chan"
  "paper-k-chan|paper protocol, guidance alone, guidance.fc_merge_channel=0.512|kinematic|$paper_n|$off $chan"
  "paper-m-chan|paper protocol, guidance alone, guidance.fc_merge_channel=0.512|mujoco|$paper_n|$off $chan"
)

start=$(date +%s)
for cell in "${cells[@]}"; do
  [[ $table_only == 1 ]] && break
  IFS='|' read -r name label plant n extra <<<"$cell"
  echo "figures.sh: $name ($n trials, $plant)" >&2
  # shellcheck disable=SC2086  # $extra is a list of arguments
  "$conav" batch --config "$config" --plant "$plant" --trials "$n" $extra --out "$out/$name" --resume -q >/dev/null
done
wall=$(( $(date +%s) - start ))

[[ $table_only == 1 ]] && wall=-1
python3 - "$out" "$table" "$wall" "$quick" "$readme" "$safety" "${cells[@]}" <<'PY'
import csv, json, sys, datetime, platform, os, re
out, table, wall, quick, readme, safety, cells = (sys.argv[1], sys.argv[2], int(sys.argv[3]), sys.argv[4] == "1",
                                                  sys.argv[5], sys.argv[6], sys.argv[7:])
this_run = "this run %d s wall, " % wall if wall >= 0 else ""  # --table-only runs nothing
rows, found, trial_s = [], {}, 0.0
for cell in cells:
    name, label, plant, n, extra = cell.split("|", 4)
    path = os.path.join(out, name, "summary.json")
    if not os.path.exists(path):
        rows.append("| %s | %s | %s | not run | | | | | | | | |" % (label, plant, n))
        continue
    s = json.load(open(path))
    found[(label, plant)] = s
    with open(os.path.join(out, name, "trials.csv")) as f:
        trial_s += sum(float(t["wall_s"]) for t in csv.DictReader(f))
    m, r = s["metrics"], s["rates"]
    mean = lambda k: m[k]["mean"]
    ci = lambda k: "%.2f–%.2f %%" % tuple(100 * v for v in r[k]["wilson95"])
    closest = s["min_obstacle_distance"]
    rows.append("| %s | %s | %d | %d | **%d** (%s) | %d | %d | %s | %d | %.3f %% | %.4f |" % (
        label, plant, s["trials"], s["reached_goal"], s["collisions"], ci("collided"), s["timeouts"],
        s["trial_errors"], "%.3f (seed %s)" % (closest, s["min_obstacle_distance_seed"]) if closest is not None else "–",
        s["supervised_trials"], 100 * (mean("override_fraction") or 0.0), mean("override_mean") or 0.0))
def replace_block(path, begin, end, lines):
    """Rewrites the lines between the two markers of `path`, if it has both."""
    text = open(path).read() if os.path.exists(path) else ""
    if begin in text and end in text:
        body = "\n".join([begin] + lines + [end])
        open(path, "w").write(re.sub(re.escape(begin) + ".*?" + re.escape(end), lambda _: body, text, flags=re.S))

head = ["| sweep | plant | trials | reached | collided (Wilson 95 %) | timed out | errors | closest (m) | "
        "trials overridden | time overridden | mean \\|u_exec − u_h\\| |", "|---|---|--:|--:|--:|--:|--:|--:|--:|--:|--:|"]
replace_block(safety, "<!-- figures.sh: table begin -->", "<!-- figures.sh: table end -->", head + rows)
with open(table, "w") as f:
    f.write("<!-- Written by scripts/figures.sh%s; do not edit by hand. -->\n\n" % (" --quick" if quick else ""))
    f.write("Written by `scripts/figures.sh%s` on %s (%s; %sthe cells' trials %.0f s on their "
            "threads), configs/paper.yaml, seeds 0 … N−1. "
            "\"Supervisor\": `supervisor.mode: speed_limit` clamps the robot's speed after the person near obstacles "
            "(configs/paper.yaml); \"guidance alone\": `--set supervisor.mode=off`. Overridden: the mean over trials "
            "of the share of time the supervisor changed the person's command, and of \\|u_exec − u_h\\| "
            "(docs/outputs.md).\n\n" % (" --quick" if quick else "", datetime.date.today().isoformat(),
                                        platform.node(), this_run, trial_s))
    f.write("\n".join(head + rows) + "\n")
print(open(table).read())

# README.md's safety rows, between its two figures.sh markers: each sweep on both plants, from the same summaries.
def fig(label, plant):
    s = found.get((label, plant))
    if s is None:
        return "not run"
    c = s["min_obstacle_distance"]
    if not s.get("complete", True):
        return "unfinished (%d trials so far)" % s["trials"]
    return "%d trials: %d / **%d** / %d, closest %s" % (s["trials"], s["reached_goal"], s["collisions"], s["timeouts"],
                                                      "%.3f m" % c if c is not None else "–")
labels = []
for cell in cells:
    label = cell.split("|", 2)[1]
    if label not in labels:
        labels.append(label)
replace_block(readme, "<!-- figures.sh: begin -->", "<!-- figures.sh: end -->",
              ["| sweep (reached / collided / timed out) | kinematic | MuJoCo |", "|---|---|---|"] +
              ["| %s | %s | %s |" % (l, fig(l, "kinematic"), fig(l, "mujoco")) for l in labels])
PY

#!/usr/bin/env python3
"""Checks one loopback run of conav-ros (tests/ros/run_ros_tests.sh) and prints
its measured figures. Standard library only.

  check_ros_run.py nominal|faults|hil-haptic|hil-robot|intruder DIR CONAV_RC

DIR holds conav/ (conav-ros --out), conav.err (its stderr), robot/ and stylus/
(the simulated nodes' outputs), and for some cases listen.json (what
conav_ros_listen saw) or intruder.json (when the second publisher spoke). Times in the nodes' files are this machine's
steady clock (CLOCK_MONOTONIC), shared by every process.
"""
import csv
import json
import os
import re
import sys

LOG_HEADER = ("t,x,y,theta,v_user,w_user,v_cmd,w_cmd,fc_v,fc_w,fo_v,fo_w,f_v,f_w,lambda_o,lambda_p,"
              "goal_x,goal_y,goal_theta,path_len,clearance,lambda_c,has_path,supervised,"
              "v_op,w_op,v_exec,w_exec,fs_v,fs_w")
# End-to-end bounds seen from the robot include two loopback hops (pose in,
# Twist out) on top of conav-ros's own reaction; this is the allowance for them.
TRANSPORT_SLACK_S = float(os.environ.get("CONAV_ROS_TRANSPORT_SLACK_S", "0.003"))

failures = []


def check(ok, what):
    print(("  ok    " if ok else "  FAIL  ") + what)
    if not ok:
        failures.append(what)


def exit_status():
    """The script's exit status: 1, with the number of failed checks printed, or 0 when every check passed."""
    if failures:
        print("%d check(s) failed" % len(failures))
        return 1
    return 0


def load_json(path):
    with open(path) as f:
        return json.load(f)


def load_rows(path):
    with open(path) as f:
        return list(csv.DictReader(f))


def events(path):
    return [(float(r["t"]), r["event"]) for r in load_rows(path)]


def event_time(evs, name, after=-1.0):
    for t, e in evs:
        if e == name and t > after:
            return t
    return None


def ms(x):
    return "n/a" if x is None else "%.3f ms" % (x * 1e3)


def common(d, rc):
    conav = os.path.join(d, "conav")
    summary = load_json(os.path.join(conav, "summary.json"))
    stats = load_json(os.path.join(conav, "ros_stats.json"))
    with open(os.path.join(conav, "log.csv")) as f:
        header = f.readline().strip()
        rows = sum(1 for _ in f)
    check(rc == 0, "conav-ros exited 0 (got %d)" % rc)
    check(header == LOG_HEADER, "log.csv has conav run's header")
    check(rows == summary["steps"], "log.csv has one row per force-loop tick (%d rows, %d steps)"
          % (rows, summary["steps"]))
    check(os.path.exists(os.path.join(conav, "scenario.yaml")), "scenario.yaml written")
    check(stats["log_dropped"] == 0, "no log record dropped")
    return summary, stats


def report(stats):
    fl = stats["force_loop"]
    print("  force loop: %.1f Hz (nominal %.0f, %s), %d ticks, %d overruns"
          % (fl["rate_hz"], fl["rate_hz_nominal"], fl["scheduler"], fl["ticks"], fl["overruns"]))
    print("    period p50 %s p99 %s max %s; jitter |period - nominal| p50 %s p99 %s max %s"
          % (ms(fl["period_s"]["p50"]), ms(fl["period_s"]["p99"]), ms(fl["period_s"]["max"]),
             ms(fl["jitter_s"]["p50"]), ms(fl["jitter_s"]["p99"]), ms(fl["jitter_s"]["max"])))
    print("    wake-up latency p99 %s; tick compute p50 %s p99 %s"
          % (ms(fl["wake_latency_s"]["p99"]), ms(fl["compute_s"]["p50"]), ms(fl["compute_s"]["p99"])))
    if "latency" not in stats:
        return
    lat = stats["latency"]
    r, s, t = lat["pose_receipt_to_command_s"], lat["pose_stamp_to_command_s"], lat["pose_stamp_to_receipt_s"]
    print("  pose message -> Twist: arrival -> publish p50 %s p99 %s max %s (%d poses)"
          % (ms(r["p50"]), ms(r["p99"]), ms(r["max"]), r["count"]))
    print("    header stamp (measurement) -> publish p50 %s p99 %s; stamp -> arrival p50 %s p99 %s"
          % (ms(s["p50"]), ms(s["p99"]), ms(t["p50"]), ms(t["p99"])))


def nominal(d, rc):
    print("nominal run (%s):" % d)
    summary, stats = common(d, rc)
    robot = load_json(os.path.join(d, "robot", "robot_report.json"))
    check(summary["outcome"] == "reached_goal", "conav-ros reached the goal (outcome %s after %.2f s)"
          % (summary["outcome"], summary["duration_s"]))
    check(not summary["collided"], "no collision seen by conav-ros (min clearance %.3f m)" % summary["min_clearance"])
    check(not robot["collided"] and robot["min_clearance"] > 0.0,
          "no collision of the true robot (min clearance %.3f m, final goal distance %.3f m)"
          % (robot["min_clearance"], robot["final_goal_distance"]))
    trips = trips_with_resume(stats)
    hiccups = [e for e, back in trips if is_hiccup(e, back)]
    for e in hiccups:
        print("  note  %s stream silent %s at t=%.3f s (roscpp hiccup, ros/ros_comm#2344): stopped, resumed by itself"
              % (e["stream"], ms(e["age_s"]), e["t"]))
    check(len(trips) == len(hiccups), "no watchdog trip but roscpp hiccups (%d trips, %d hiccups; the robot node's "
          "longest pose publish gap %s)" % (len(trips), len(hiccups), ms(robot.get("max_publish_gap_s"))))
    fl = stats["force_loop"]
    check(abs(fl["rate_hz"] - fl["rate_hz_nominal"]) < 0.05 * fl["rate_hz_nominal"],
          "force loop within 5%% of its rate (%.1f Hz)" % fl["rate_hz"])
    twists = load_rows(os.path.join(d, "robot", "robot_twists.csv"))
    check(len(twists) > 0 and float(twists[-1]["v"]) == 0.0 and float(twists[-1]["w"]) == 0.0,
          "the last Twist the robot got is zero")
    report(stats)


# roscpp publishers now and then hold a message back for ~100 ms (its poll loop's
# timeout; ros/ros_comm#2344), here about once in two minutes under load. The
# watchdog then rightly stops the robot until the next pose, a few ms later.
# Such a trip is a "hiccup": stale, and over within HICCUP_S by itself.
HICCUP_S = 0.05


def trips_with_resume(stats):
    """[(trip event, seconds until the next resume or None)] in episode time."""
    evs = stats["watchdog"]["events"]
    out = []
    for i, e in enumerate(evs):
        if not e["tripped"]:
            continue
        nxt = next((f for f in evs[i + 1:] if not f["tripped"]), None)
        out.append((e, None if nxt is None else nxt["t"] - e["t"]))
    return out


def is_hiccup(trip, back_after):
    return trip["fault"] == "stale" and back_after is not None and back_after <= HICCUP_S


def first_twist(twists, after, zero):
    for t, v, w in twists:
        if t > after and ((v == 0.0 and w == 0.0) == zero):
            return t
    return None


def faults(d, rc):
    print("fault run (%s):" % d)
    summary, stats = common(d, rc)
    limit = stats["watchdog"]["limit_s"]
    period = 1.0 / stats["force_loop"]["rate_hz_nominal"]
    twists = [(float(r["t"]), float(r["v"]), float(r["w"])) for r in load_rows(os.path.join(d, "robot", "robot_twists.csv"))]
    forces = [(float(r["t"]), float(r["force"])) for r in load_rows(os.path.join(d, "stylus", "stylus_forces.csv"))]
    rev = events(os.path.join(d, "robot", "robot_events.csv"))
    sev = events(os.path.join(d, "stylus", "stylus_events.csv"))
    with open(os.path.join(d, "conav.err")) as f:
        err = f.read()
    check(summary["outcome"] == "operator_stopped", "SIGINT ended the run (outcome %s)" % summary["outcome"])
    check(len(twists) > 0 and twists[-1][1] == 0.0 and twists[-1][2] == 0.0, "the last Twist the robot got is zero")
    check(len(forces) > 0 and forces[-1][1] == 0.0, "the last force the stylus got is zero")

    def stale(name, pause_event, resume_event, evs):
        t_last = event_time(evs, pause_event)
        t_back = event_time(evs, resume_event)
        if t_last is None or t_back is None:
            check(False, "%s: pause and resume recorded" % name)
            return
        moving = first_twist(twists, t_last - 0.05, False)
        check(moving is not None and moving < t_last, "%s: the robot was moving before the stream stopped" % name)
        tz = first_twist(twists, t_last, True)
        after = None if tz is None else tz - t_last - limit
        check(tz is not None and -period <= after <= 2 * period + TRANSPORT_SLACK_S,
              "%s: zero Twist %s after the %.0f ms limit (bound: 2 periods = %s, + %s loopback allowance)"
              % (name, ms(after), limit * 1e3, ms(2 * period), ms(TRANSPORT_SLACK_S)))
        held = [t for t, v, w in twists if tz is not None and tz <= t < t_back and (v != 0.0 or w != 0.0)]
        check(tz is not None and not held, "%s: zero until the stream returns (%d non-zero Twists)" % (name, len(held)))
        bound = t_last + limit + 2 * period + TRANSPORT_SLACK_S
        pushed = [f for t, f in forces if bound <= t < t_back and f != 0.0]
        before = [f for t, f in forces if t_last - 0.2 <= t < t_last and f != 0.0]
        check(not pushed, "%s: zero force on the stylus from the limit until the stream returns (%d non-zero; %d "
              "non-zero in the 200 ms before)" % (name, len(pushed), len(before)))
        tr = first_twist(twists, t_back, False)
        check(tr is not None and tr - t_back < 0.05, "%s: guidance resumes %s after the stream returns"
              % (name, ms(None if tr is None else tr - t_back)))

    def nan(name, event, evs, fresh_after_s):
        t_nan = event_time(evs, event)
        if t_nan is None:
            check(False, "%s: NaN sent" % name)
            return
        tz = first_twist(twists, t_nan - 1e-4, True)
        after = None if tz is None else tz - t_nan
        check(tz is not None and after <= 2 * period + TRANSPORT_SLACK_S,
              "%s: zero Twist %s after the NaN message (bound: 2 periods + loopback allowance)" % (name, ms(after)))
        tr = first_twist(twists, t_nan, False)
        check(tr is not None and tr - t_nan < fresh_after_s + 0.05,
              "%s: guidance resumes %s after it, with the next valid message" % (name, ms(None if tr is None else tr - t_nan)))

    stale("pose stream stopped", "pose_pause_after_last_publish", "pose_resume_first_publish", rev)
    nan("NaN pose", "nan_pose_published", rev, 1.0 / 120)
    stale("stylus stream stopped", "stylus_pause_after_last_publish", "stylus_resume_first_publish", sev)
    nan("NaN stylus", "nan_stylus_published", sev, 1e-3)
    check("pose 'robot/pose' sent an invalid message (non-finite value" in err,
          "a clear log line names the NaN pose")
    check("is stale" in err and "commanding zero velocity and zero force" in err, "a clear log line names the stale stream")
    t0 = stats["start_steady_s"]
    expected = [("pose", event_time(rev, "pose_pause_after_last_publish"), limit),
                ("pose", event_time(rev, "nan_pose_published"), 0.0),
                ("stylus", event_time(sev, "stylus_pause_after_last_publish"), limit),
                ("stylus", event_time(sev, "nan_stylus_published"), 0.0)]
    matched, extra = set(), []
    for e, back in trips_with_resume(stats):
        at = t0 + e["t"]
        hit = next((i for i, (stream, t, delay) in enumerate(expected)
                    if i not in matched and t is not None and stream == e["stream"]
                    and -0.002 <= at - (t + delay) <= 0.02), None)
        if hit is not None:
            matched.add(hit)
        elif is_hiccup(e, back):
            print("  note  %s stream silent %s at t=%.3f s (roscpp hiccup, ros/ros_comm#2344): stopped, resumed by itself"
                  % (e["stream"], ms(e["age_s"]), e["t"]))
        else:
            extra.append(e)
    check(len(matched) == 4, "each of the four injected faults tripped the watchdog (%d of 4)" % len(matched))
    check(not extra, "no other watchdog trip (%d besides roscpp hiccups)" % len(extra))
    limit_events = [e for e in stats["watchdog"]["events"] if e["tripped"] and e["fault"] == "stale"]
    for e in limit_events:
        check(e["age_s"] - limit <= 2 * period,
              "conav-ros tripped %s after the limit on its own clock (%s)" % (ms(e["age_s"] - limit), e["stream"]))
    report(stats)


def documented_namespaces():
    """The MarkerArray namespaces docs/ros.md lists in its RViz section's table."""
    doc = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "docs", "ros.md")
    with open(doc) as f:
        text = f.read()
    section = text.split("\n## RViz", 1)[1].split("\n## ", 1)[0]
    return set(re.findall(r"^\| `([a-z_]+)` \|", section, re.M))


def identity(summary, stats, plant, op):
    check(summary["plant"] == plant and stats["plant"] == plant, "plant recorded as %s (summary %s, ros_stats %s)"
          % (plant, summary["plant"], stats["plant"]))
    check(summary["operator"] == op and stats["operator"] == op, "operator recorded as %s (summary %s, ros_stats %s)"
          % (op, summary["operator"], stats["operator"]))


def loop_rate(stats):
    fl = stats["force_loop"]
    check(abs(fl["rate_hz"] - fl["rate_hz_nominal"]) < 0.05 * fl["rate_hz_nominal"],
          "force loop within 5%% of its rate (%.1f Hz)" % fl["rate_hz"])


def hil_haptic(d, rc):
    print("hardware in the loop, haptic device -> simulated MuJoCo Jetbot (%s):" % d)
    summary, stats = common(d, rc)
    identity(summary, stats, "mujoco", "ros-haptic")
    check(summary["outcome"] in ("reached_goal", "timeout"), "the episode ran to its end (outcome %s after %.2f s)"
          % (summary["outcome"], summary["duration_s"]))
    check(not summary["collided"], "no collision of the simulated Jetbot (min clearance %.3f m, final goal distance "
          "%.3f m)" % (summary["min_clearance"], summary["final_goal_distance"]))
    loop_rate(stats)
    sim, wall = stats["sim_time_s"], stats["wall_time_s"]
    check(wall > 1.0 and abs(sim - wall) <= 0.01 * wall + 0.002,
          "sim time tracks wall time (%.3f s simulated in %.3f s, %+.2f %%)" % (sim, wall, 100.0 * (sim - wall) / wall))
    listen = load_json(os.path.join(d, "listen.json"))
    check(stats["sim_pose_published"] > 0 and listen["sim_poses"] > 0.9 * stats["sim_pose_published"],
          "the simulated pose reached the lab on conav/sim_pose (%d published, %d received)"
          % (stats["sim_pose_published"], listen["sim_poses"]))
    rate = listen["sim_pose_rate_hz"]
    check(abs(rate - 120.0) < 12.0, "the simulated pose at its configured 120 Hz (%.1f Hz received)" % rate)
    expected = documented_namespaces()
    check(len(expected) >= 9, "docs/ros.md lists the MarkerArray namespaces (%s)" % ", ".join(sorted(expected)))
    check(set(listen["namespaces"]) == expected, "the MarkerArray carries exactly the documented namespaces (got %s)"
          % ", ".join(sorted(listen["namespaces"])))
    check(listen["marker_frames"] == ["world"], "markers in the world frame (got %s)" % listen["marker_frames"])
    check("world -> conav_robot" in listen["tf"] and listen["tf_messages"] > 0,
          "TF world -> conav_robot published (%d messages, %s)" % (listen["tf_messages"], listen["tf"]))
    expected_markers = 20.0 * wall  # --markers-rate 20
    check(0.8 * expected_markers <= stats["markers_published"] <= expected_markers + 2
          and listen["marker_messages"] >= 0.9 * stats["markers_published"],
          "markers at their 20 Hz (%d published in %.2f s, %d received)"
          % (stats["markers_published"], wall, listen["marker_messages"]))
    forces = [float(r["force"]) for r in load_rows(os.path.join(d, "stylus", "stylus_forces.csv"))]
    check(any(f > 0.0 for f in forces) and forces[-1] == 0.0,
          "the stylus felt the guidance (max %.2f N) and zero force last" % max(forces + [0.0]))
    print("  sim pose: %d published, %.1f Hz received; markers %d; sim %.3f s, wall %.3f s"
          % (stats["sim_pose_published"], rate, stats["markers_published"], sim, wall))
    report(stats)


def hil_robot(d, rc):
    print("hardware in the loop, virtual pilot -> robot over ROS (%s):" % d)
    summary, stats = common(d, rc)
    identity(summary, stats, "ros", "pilot")
    robot = load_json(os.path.join(d, "robot", "robot_report.json"))
    check(summary["outcome"] in ("reached_goal", "timeout"), "the episode ran to its end (outcome %s after %.2f s)"
          % (summary["outcome"], summary["duration_s"]))
    check(not summary["collided"] and not robot["collided"] and robot["min_clearance"] > 0.0,
          "no collision (min clearance %.3f m at the robot, final goal distance %.3f m)"
          % (robot["min_clearance"], robot["final_goal_distance"]))
    trips = trips_with_resume(stats)
    hiccups = [e for e, back in trips if is_hiccup(e, back)]
    check(len(trips) == len(hiccups), "no watchdog trip but roscpp hiccups (%d trips, %d hiccups)"
          % (len(trips), len(hiccups)))
    check("stylus" not in stats.get("streams", {}), "no stylus stream watched (the operator is simulated)")
    loop_rate(stats)
    twists = load_rows(os.path.join(d, "robot", "robot_twists.csv"))
    moving = [r for r in twists if float(r["v"]) != 0.0]
    check(len(moving) > 0 and float(twists[-1]["v"]) == 0.0 and float(twists[-1]["w"]) == 0.0,
          "the pilot drove the robot (%d non-zero Twists) and the last Twist is zero" % len(moving))
    report(stats)


def intruder(d, rc):
    print("a second publisher on the pose topic (%s):" % d)
    summary, stats = common(d, rc)
    limit = stats["watchdog"]["limit_s"]
    period = 1.0 / stats["force_loop"]["rate_hz_nominal"]
    spoke = load_json(os.path.join(d, "intruder.json"))
    t_first, t_last = spoke["first_publish_s"], spoke["last_publish_s"]
    check(spoke["messages"] > 10 and t_first > 0.0, "the intruder published (%d messages)" % spoke["messages"])
    twists = [(float(r["t"]), float(r["v"]), float(r["w"])) for r in load_rows(os.path.join(d, "robot", "robot_twists.csv"))]
    with open(os.path.join(d, "conav.err")) as f:
        err = f.read()
    check(summary["outcome"] == "operator_stopped", "SIGINT ended the run (outcome %s)" % summary["outcome"])
    moving = first_twist(twists, t_first - 0.05, False)
    check(moving is not None and moving < t_first, "the robot was moving before the intruder spoke")
    tz = first_twist(twists, t_first, True)
    after = None if tz is None else tz - t_first
    check(tz is not None and after <= 2 * period + TRANSPORT_SLACK_S,
          "zero Twist %s after the intruder's first message (bound: 2 periods + loopback allowance)" % ms(after))
    held = [t for t, v, w in twists if tz is not None and tz <= t < t_last + limit and (v != 0.0 or w != 0.0)]
    check(tz is not None and not held, "zero while it publishes and for the %.0f ms hold after (%d non-zero Twists)"
          % (limit * 1e3, len(held)))
    tr = first_twist(twists, t_last + limit, False)
    check(tr is not None and tr - (t_last + limit) < 0.05, "guidance resumes %s after the hold ends"
          % ms(None if tr is None else tr - (t_last + limit)))
    named = [l for l in err.splitlines() if "/conav_intruder" in l and "/conav_sim_robot" in l]
    check(len(named) > 0, "a log line names both nodes (%s)" % (named[0].strip() if named else "none"))
    t0 = stats["start_steady_s"]
    trips = [e for e in stats["watchdog"]["events"] if e["tripped"] and e["stream"] == "pose"
             and -0.002 <= t0 + e["t"] - t_first <= 2 * period + 0.02]
    check(len(trips) == 1 and trips[0]["fault"] == "invalid value" and "/conav_intruder" in trips[0]["text"],
          "the watchdog tripped on the pose stream as invalid, naming the intruder (%s)"
          % (trips[0]["text"] if trips else "no trip"))
    report(stats)


def main():
    kind, d, rc = sys.argv[1], sys.argv[2], int(sys.argv[3])
    {"nominal": nominal, "faults": faults, "hil-haptic": hil_haptic, "hil-robot": hil_robot,
     "intruder": intruder}[kind](d, rc)
    return exit_status()


if __name__ == "__main__":
    sys.exit(main())

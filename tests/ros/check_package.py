#!/usr/bin/python3
"""What a ROS workspace sees of conav: package.xml validates with catkin_pkg
(format 3, build_type cmake, the project's version), and every launch file
under launch/ loads with roslaunch's own parser, with and without record:=true,
each conav node's executable is one the build installs to lib/conav, and each
of its options is one that program's --help lists. Debian's python3-catkin-pkg
and python3-roslaunch; no master is started.

  check_package.py SOURCE_DIR BUILD_DIR PROJECT_VERSION
"""
import os
import shlex
import subprocess
import sys

import catkin_pkg.package
import yaml
import roslaunch.config
import roslaunch.xmlloader

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
# The checks' printing and tally, and the namespaces docs/ros.md lists.
from check_ros_run import check, documented_namespaces, exit_status  # noqa: E402


def main():
    src, build, version = sys.argv[1], sys.argv[2], sys.argv[3]
    try:
        warnings = []
        pkg = catkin_pkg.package.parse_package(os.path.join(src, "package.xml"), warnings=warnings)  # validates
        check(not warnings, "package.xml validates with catkin_pkg, no warnings (%s)" % "; ".join(warnings))
    except catkin_pkg.package.InvalidPackage as e:
        check(False, "package.xml validates with catkin_pkg: %s" % e)
        return 1
    check(pkg.package_format == 3, "package.xml is format 3 (got %s)" % pkg.package_format)
    check(pkg.name == "conav", "the package is named conav (got %s)" % pkg.name)
    check(pkg.get_build_type() == "cmake", "build_type cmake (got %s)" % pkg.get_build_type())
    check(pkg.version == version, "its version is the project's (%s, project %s)" % (pkg.version, version))

    # roslaunch resolves $(find conav) through ROS_PACKAGE_PATH: the source tree is the package.
    os.environ["ROS_PACKAGE_PATH"] = src + os.pathsep + os.environ.get("ROS_PACKAGE_PATH", "")
    programs = {"conav-ros": os.path.join(build, "src", "ros", "conav-ros"),
                "conav_ros_sim_robot": os.path.join(build, "src", "ros", "conav_ros_sim_robot"),
                "conav_ros_sim_stylus": os.path.join(build, "src", "ros", "conav_ros_sim_stylus")}
    helps = {}
    for name, path in programs.items():
        helps[name] = subprocess.run([path, "--help"], capture_output=True, text=True).stdout
        check("--config" in helps[name], "%s --help lists its options" % name)
    launch_dir = os.path.join(src, "launch")
    files = sorted(f for f in os.listdir(launch_dir) if f.endswith(".launch"))
    check({"lab.launch", "hil_haptic.launch", "hil_robot.launch", "loopback.launch"} <= set(files),
          "launch/ has the lab, the two hardware-in-the-loop modes and the loopback simulation (%s)" % ", ".join(files))
    for f in files:
        for record in ("false", "true"):
            args = ["scenario:=/tmp/s.yaml", "out:=/tmp/out", "record:=" + record]
            config = roslaunch.config.ROSLaunchConfig()
            loader = roslaunch.xmlloader.XmlLoader()
            try:
                loader.load(os.path.join(launch_dir, f), config, argv=["roslaunch"] + args, verbose=False)
            except Exception as e:  # roslaunch raises its own XmlParseException and others
                check(False, "%s (record:=%s) loads: %s" % (f, record, e))
                continue
            nodes = config.nodes
            conav_nodes = [n for n in nodes if n.package == "conav"]
            check(len(conav_nodes) > 0, "%s (record:=%s) loads: %d nodes" % (f, record, len(nodes)))
            bags = [n for n in nodes if n.package == "rosbag"]
            check(len(bags) == (1 if record == "true" else 0),
                  "%s: rosbag record only with record:=true (%d with %s)" % (f, len(bags), record))
            for n in bags:
                check(n.args.split()[0] == "-O" and n.args.split()[1].startswith("/tmp/out"),
                      "%s: the bag goes into the output folder (%s)" % (f, n.args.split()[1]))
            if record == "true":
                continue
            for n in conav_nodes:
                check(n.type in programs, "%s: node %s runs %s, which the build installs to lib/conav" % (f, n.name, n.type))
                if n.type not in programs:
                    continue
                options = [t.split("=")[0] for t in shlex.split(n.args) if t.startswith("--")]
                unknown = [o for o in options if o + " " not in helps[n.type] and o + "," not in helps[n.type]]
                check(not unknown, "%s: node %s's options are all %s's (%d; unknown: %s)"
                      % (f, n.name, n.type, len(options), ", ".join(unknown) or "none"))
    rviz = yaml.safe_load(open(os.path.join(launch_dir, "conav.rviz")))
    displays = {d["Class"]: d for d in rviz["Visualization Manager"]["Displays"]}
    markers = displays.get("rviz/MarkerArray", {})
    check(markers.get("Marker Topic") == "/conav/markers", "conav.rviz shows the MarkerArray on /conav/markers (%s)"
          % markers.get("Marker Topic"))
    namespaces = set(markers.get("Namespaces", {}))
    check(namespaces == documented_namespaces(), "conav.rviz lists the documented marker namespaces (%s)"
          % ", ".join(sorted(namespaces)))
    check("rviz/TF" in displays and rviz["Visualization Manager"]["Global Options"]["Fixed Frame"] == "world",
          "conav.rviz shows the TF in the world frame")
    return exit_status()


if __name__ == "__main__":
    sys.exit(main())

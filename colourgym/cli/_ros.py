"""``colourgym ros``: the ROS 1 colour-naming node."""

from __future__ import annotations

import argparse

from colourgym.cli._command import Command


def add(parser: argparse.ArgumentParser) -> None:
    """The model file and the ROS arguments passed through."""
    parser.add_argument("--model", help="the model file (default: the ~model private parameter)")
    parser.add_argument(
        "ros_args",
        nargs="*",
        metavar="ROS_ARG",
        help="ROS remappings and private parameters, e.g. image:=/camera/image_raw _max_rate:=15",
    )


def run(args: argparse.Namespace) -> int:
    """Run the node until ROS shuts it down."""
    from colourgym.deploy._ros import run_node

    return run_node(args.model, args.ros_args)


COMMAND = Command(
    "ros",
    help="run the ROS 1 colour-naming node (Debian's rospy)",
    description="Name the regions of camera frames (sensor_msgs/Image) and publish "
    "colourgym_msgs/NamedRegions; ~add_answer and ~train services add a person's answer and "
    "retrain. Topics, rate and the rest are private parameters (_max_rate:=15).",
    add=add,
    run=run,
)

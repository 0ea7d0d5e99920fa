"""`robobasis robots`: the registered robots, their limits and plugins, and what failed."""

from __future__ import annotations

import argparse
import inspect
import math
from typing import Any

from robobasis.cli import _common
from robobasis.core.framework.robot import Robot


def _robot_summary(robot: Robot, origins: dict[str, str]) -> dict[str, Any]:
    lim = robot.model.limits
    return {
        "name": robot.name,
        "adapter": robot.adapter.name,
        "description": robot.adapter.description,
        "dof": robot.dof,
        "base_frame": robot.model.base_frame,
        "tool_frame": robot.model.tool_frame,
        "executor": robot.config.executor,
        "plugin": origins.get(f"adapter:{robot.adapter.name}", "registered directly"),
        "ik_solver": type(robot.ik).__name__,
        "collision_shapes": len(robot.collision_geometry.shapes),
        "links_without_collision_shapes": robot.collision_geometry.missing,
        "joints": [
            {
                "name": name,
                "lower": float(lim.lower[i]),
                "upper": float(lim.upper[i]),
                "velocity": float(lim.velocity[i]),
                "effort": float(lim.effort[i]),
            }
            for i, name in enumerate(robot.model.joint_names)
        ],
    }


def cmd_robots(args: argparse.Namespace) -> int:
    registry = _common.registry(args)
    robots = registry.available()
    registry.check_executors()
    failures = [f._asdict() for f in registry.failures]
    executors = {
        name: (inspect.getdoc(factory) or "").split("\n\n")[0].replace("\n", " ")
        for name, factory in sorted(registry.plugins.executors.items())
    }
    if args.json:
        origins = registry.plugins.origins
        _common.print_json(
            {
                "robots": [_robot_summary(r, origins) for r in robots],
                "unconfigured_adapters": registry.unconfigured,
                "executors": executors,
                "failed": failures,
            }
        )
        return 0
    for robot in robots:
        lim = robot.model.limits
        print(
            f"{robot.name}: {robot.adapter.description} ({robot.dof} DoF, "
            f"{robot.model.base_frame} -> {robot.model.tool_frame}, IK {type(robot.ik).__name__})"
        )
        for i, name in enumerate(robot.model.joint_names):
            print(
                f"  {name:<20} [{math.degrees(lim.lower[i]):8.1f}, "
                f"{math.degrees(lim.upper[i]):7.1f}] deg"
                f"  {math.degrees(lim.velocity[i]):6.1f} deg/s  {lim.effort[i]:6.1f} N m"
            )
        source = registry.plugins.origins.get(
            f"adapter:{robot.adapter.name}", "registered directly"
        )
        print(f"  plugin: {source}")
        geometry = robot.collision_geometry
        padding_mm = robot.config.collision.padding * 1e3
        print(f"  collision: {len(geometry.shapes)} shapes, padding {padding_mm:g} mm")
        if geometry.missing:
            print(
                f"  WARNING: links drawn but without collision shapes (never checked): "
                f"{', '.join(geometry.missing)}"
            )
    for name in registry.unconfigured:
        source = registry.plugins.origins.get(f"adapter:{name}", "registered directly")
        print(
            f"NOT CONFIGURED {name} (from {source}): loaded, but no [robots] table in "
            f"{registry.label} uses it; to use it, add:\n"
            f'  [robots.{name}]\n  adapter = "{name}"\n'
            "  base_pose = { position = [0.0, 0.0, 0.0] }   # where it stands in the world"
        )
    print("executors (executor = NAME in a [robots] table; options in executor_options):")
    for name, summary in executors.items():
        print(f"  {name}: {summary}")
    for failure in registry.failures:
        print(f"FAILED {failure.name} ({failure.source}): {failure.reason}")
    return 0

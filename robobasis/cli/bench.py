"""`robobasis bench SUITE`: the benchmarks, with their peers (JSON with --json)."""

from __future__ import annotations

import argparse

from robobasis.cli import _common
from robobasis.cli._common import CommandError
from robobasis.cli._parser import PEER_SUITES


def cmd_bench(args: argparse.Namespace) -> int:
    from robobasis.benchmarks import dmp as dmp_bench
    from robobasis.benchmarks import ik as ik_bench

    if args.peers and args.suite not in (*PEER_SUITES, "targets"):
        raise CommandError(
            f"bench {args.suite} has no peers; --peers applies to: {', '.join(PEER_SUITES)}"
        )
    registry = _common.registry(args)
    if args.suite == "targets":
        from robobasis.benchmarks import targets

        data = targets.run(registry)
        if args.json:
            _common.print_json(data)
        else:
            print(targets.format_table(data))
        return 0
    if args.suite != "ik":
        if args.suite == "kinematics":
            from robobasis.benchmarks import kinematics as kinematics_bench

            data = kinematics_bench.run(registry, args.robots or registry.names, seed=args.seed)
        elif args.suite == "executor":
            from robobasis.benchmarks import executor as executor_bench

            data = executor_bench.run(registry, robots=args.robots or executor_bench.ROBOTS)
        elif args.suite == "startup":
            from robobasis.benchmarks import startup as startup_bench

            data = startup_bench.run(rounds=max(args.rounds, 5))
        elif args.suite == "collision":
            from robobasis.benchmarks import collision as collision_bench

            data = collision_bench.run(registry)
        elif args.suite == "sweep":
            from robobasis.benchmarks import sweep as sweep_bench

            data = sweep_bench.run()
        elif args.suite == "vision":
            from robobasis.benchmarks import vision as vision_bench

            data = vision_bench.run(peers=args.peers)
        else:
            data = dmp_bench.report(args.suite, registry, peers=args.peers)
        if args.json:
            _common.print_json(data)
        else:
            for row in data["results"]:
                print(
                    ", ".join(
                        f"{k} {v:.4g}" if isinstance(v, float) else f"{k} {v}"
                        for k, v in row.items()
                    )
                )
        return 0
    names = args.robots or registry.names
    report = ik_bench.run(
        registry, names, samples=args.samples, rounds=args.rounds, seed=args.seed, peers=args.peers
    )
    if args.json:
        _common.print_json(report)
    else:
        print(ik_bench.format_table(report))
    return 0

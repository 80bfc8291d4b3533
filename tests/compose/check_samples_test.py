#!/usr/bin/env python3
"""check_samples.py fleet on made-up RobotState records (ctest label "unit"): the failover
window's bounds (--switch: the switch's run of braked steps; 10 % besides it; stale growth)
and the plain 10 % rule, each on a record that holds and one that breaks it."""
import json
import os
import subprocess
import sys
import tempfile
import unittest

CHECK = os.path.join(os.path.dirname(os.path.abspath(__file__)), "check_samples.py")


def record(path, robots, steps, braked):
    """RobotState of `robots` for k in `steps`; braked[robot]: the steps without a torque, each
    one stale interval (the plant brakes and counts it)."""
    with open(path, "w", encoding="utf-8") as f:
        for robot in robots:
            stale = 0
            for k in steps:
                idle = k in braked.get(robot, ())
                stale += idle
                f.write(json.dumps({"robot_id": robot, "k": k, "sent_ns": 1000 + k,
                                    "tau_applied_Nm": [0.0, 0.0] if idle else [0.5, -0.2],
                                    "stale_intervals": stale}) + "\n")


def fleet(path, *options):
    return subprocess.run([sys.executable, CHECK, "fleet", path, "--robots", "1-3", "--min",
                           "40", "--from-k", "100", "--to-k", "140", *options],
                          capture_output=True, text=True, check=False)


class FleetSwitch(unittest.TestCase):
    def setUp(self):
        self.dir = tempfile.TemporaryDirectory()
        self.path = os.path.join(self.dir.name, "states.jsonl")

    def tearDown(self):
        self.dir.cleanup()

    def check(self, braked, *options):
        record(self.path, [1, 2, 3], range(90, 150), braked)
        return fleet(self.path, *options)

    def test_a_switch_and_load_stalls_within_the_bounds_pass(self):
        # CI's failing window (stop 20): the switch's 3 steps, then 3 single or paired stalls.
        r = self.check({1: {100, 101, 102, 108, 109, 140}}, "--switch", "5")
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertIn("longest run without a torque 3", r.stdout)

    def test_a_switch_longer_than_its_bound_fails(self):
        r = self.check({2: set(range(104, 110))}, "--switch", "5")
        self.assertEqual(r.returncode, 1)
        self.assertIn("robot 2: 6 steps in a row without a torque", r.stderr)

    def test_more_than_ten_percent_besides_the_switch_fails(self):
        # 41 samples: 4 braked steps allowed besides the switch's run; 5 fail.
        r = self.check({3: {100, 101, 110, 115, 120, 125, 130}}, "--switch", "5")
        self.assertEqual(r.returncode, 1)
        self.assertIn("robot 3: 5 of 41 samples apply no torque besides the switch's 2", r.stderr)
        self.assertIn("robot 1: no torque at k = []", r.stderr)  # every robot listed

    def test_the_plain_rule_allows_ten_percent(self):
        self.assertEqual(self.check({1: {110, 120, 130, 135}}).returncode, 0)
        r = self.check({1: {110, 120, 130, 135, 139}})
        self.assertEqual(r.returncode, 1)
        self.assertIn("robot 1: 5 of 41 samples apply no torque (at most 4)", r.stderr)

    def test_max_stale_bounds_the_stale_growth(self):
        self.assertEqual(self.check({}, "--max-stale", "0").returncode, 0)
        r = self.check({2: {120}}, "--max-stale", "0")
        self.assertEqual(r.returncode, 1)
        self.assertIn("robot 2: stale intervals grew by 1, more than 0", r.stderr)

    def test_switch_and_max_stale_exclude_each_other(self):
        r = self.check({}, "--switch", "5", "--max-stale", "5")
        self.assertEqual(r.returncode, 1)
        self.assertIn("exclude each other", r.stderr)


if __name__ == "__main__":
    unittest.main()

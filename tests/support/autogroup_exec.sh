#!/bin/sh
# autogroup_exec.sh NICE CMD [ARGS...]: sets the niceness of this process's autogroup to NICE,
# then runs CMD in its place. Run it as the first process of a new session (`setsid`): that
# session is a new autogroup, so CMD (a test's service or probe) gets the CPU weight of NICE
# against every other session of the machine (with kernel.sched_autogroup_enabled = 1 the CFS
# weighs sessions as groups: the nice value of a process counts only within its session).
# Best effort: without autogroups (or the right) CMD runs unchanged. (tests/support/lib.sh)
nice=$1
shift
if [ -w /proc/self/autogroup ]; then echo "$nice" >/proc/self/autogroup 2>/dev/null || true; fi
exec "$@"

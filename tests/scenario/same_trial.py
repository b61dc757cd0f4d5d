"""Whether two results files are the same trial: everything but the wall times, the world file's path
(a copy in each trial folder) and how often UDP lost (or delayed) a datagram. Prints what differs and
exits 1, or prints LABEL with the trial's steps, Util_Final and state hash.
    same_trial.py ONE.json TWO.json LABEL"""
import json
import sys

one, two = (json.load(open(p)) for p in sys.argv[1:3])
for r in (one, two):
    for k in ("wall_time_s", "stepping_wall_time_s", "world_file"):
        r.pop(k)
    for k in ("resent", "repeated"):
        r["counters"].pop(k)
if one != two:
    for k in one:
        if one[k] != two.get(k):
            print(f"differs: {k}: {one[k]!r:.200} vs {two.get(k)!r:.200}")
    sys.exit(1)
assert one["steps"] > 500, one["steps"]
print(f"{sys.argv[3]}: {one['steps']} steps, Util_Final {one['util_final']:.1f}, state {one['state_hash']}")

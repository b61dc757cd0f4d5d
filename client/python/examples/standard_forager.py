"""The study's Standard forager (SPEC 5.1) in Python.

Over LCM, as a robot process:   python standard_forager.py --robot robot1 --lcm-url URL
In process, in a trial of its own (the other robots troupe's C++ controllers, --others):
                                python standard_forager.py --robot robot0 --world worlds/env1.yaml --seed 2
"""
import argparse
import math
import random

from troupe import Command, GripperAction as G, LiftState, PaddleState, Robot

CRUISE, SERVO, HOMING = 0.3, 0.15, 0.3      # m/s
OBSTACLE_M, PATH_HALF_WIDTH_M = 0.6, 0.20   # Obstacle Detected: a laser return in the robot's path
DETECT_M = 1.2                              # Puck Detected


class StandardForager:
    def __init__(self, seed):
        self.rng = random.Random(seed)
        self.home = None
        self.busy, self.left, self.rate, self.walk_steps, self.walk_rate = None, 0, 0.0, 20, 0.0

    def step(self, r):
        g = r.gripper
        closed, grasping = g.state == PaddleState.CLOSED, g.state == PaddleState.CLOSED and g.lift == LiftState.UP
        beam = g.break_beam
        obstacle = min(((d, r.laser.bearing(i)) for i, d in enumerate(r.laser.ranges)
                        if d < OBSTACLE_M and abs(d * math.sin(r.laser.bearing(i))) < PATH_HALF_WIDTH_M), default=None)
        puck = next((b for b in r.blobfinder.blobs if b.range <= DETECT_M), None)
        home = self.home.contains(r.gps.x, r.gps.y)
        if self.busy is None:  # a multi-step behaviour runs to its end; otherwise the network decides
            if obstacle:
                self.busy, self.left = "collision_avoidance", 15
                self.rate = math.radians(self.rng.uniform(20, 40)) * (-1 if obstacle[1] >= 0 else 1)
            elif beam and not grasping:
                self.busy = "grasp_puck"
            elif grasping and beam:
                if home:
                    self.busy, self.left = "drop_puck", 22
            elif closed:
                self.busy, self.left = "drop_puck", 22  # closed on nothing: open again
        if self.busy == "collision_avoidance":
            self.left -= 1
            if self.left <= 0:
                self.busy = None
            return Command(0.0, self.rate, behaviour="collision_avoidance")
        if self.busy == "grasp_puck":
            if g.state != PaddleState.CLOSED:
                return Command(gripper=G.CLOSE, behaviour="grasp_puck")
            if beam and g.lift != LiftState.UP:
                return Command(gripper=G.LIFT, behaviour="grasp_puck")
            self.busy = None
            return Command(behaviour="grasp_puck")
        if self.busy == "drop_puck":  # lower, open, back off 10 steps, turn away 12
            if g.lift != LiftState.DOWN:
                return Command(gripper=G.LOWER, behaviour="drop_puck")
            if g.state != PaddleState.OPEN:
                return Command(gripper=G.OPEN, behaviour="drop_puck")
            self.left -= 1
            if self.left <= 0:
                self.busy = None
            return Command(-0.2 if self.left >= 12 else 0.0, 0.0 if self.left >= 12 else math.radians(90), behaviour="drop_puck")
        if grasping and beam:
            return self.homing(r)
        if puck and not grasping and not beam:
            return Command(SERVO, max(-1.05, min(1.05, 1.5 * puck.bearing)), behaviour="visual_servo")
        if self.walk_steps >= 20:
            self.walk_rate, self.walk_steps = math.radians(self.rng.uniform(-20, 20)), 0
        self.walk_steps += 1
        return Command(CRUISE, self.walk_rate, behaviour="random_walk")

    def homing(self, r):
        h = self.home
        margin = min(0.5, (h.y_max - h.y_min) / 2)
        ty = max(h.y_min + margin, min(h.y_max - margin, r.gps.y))
        err = math.atan2(ty - r.gps.y, (h.x_min + h.x_max) / 2 - r.gps.x) - r.gps.heading
        err = math.atan2(math.sin(err), math.cos(err))
        forward = HOMING * math.cos(err) if abs(err) < math.radians(80) else 0.0
        return Command(forward, max(-1.05, min(1.05, 1.5 * err)), behaviour="homing")


def main():
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--robot", required=True)
    ap.add_argument("--lcm-url", default="")
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--secret-file")
    ap.add_argument("--wait", action="store_true", help="attach again when detached or the server restarts")
    ap.add_argument("--world", help="run in process (troupe.engine) in a trial of this world, instead of over LCM")
    ap.add_argument("--others", default="standard", help="in process: the C++ algorithm of the other robots")
    a = ap.parse_args()
    forager = StandardForager(f"{a.seed}:{a.robot}")

    def attached(attachment):
        forager.__init__(f"{a.seed}:{a.robot}")  # a new attachment starts afresh, as a rebooted robot would
        forager.home = attachment.home

    if a.world:  # the same step function and on_attach, the other transport
        from troupe.engine import Trial
        trial = Trial(a.world, seed=a.seed, algorithm=a.others)
        trial.attach(a.robot, forager.step, on_attach=attached)
        status = trial.run()
        robots = {r["name"]: r["deposits"] for r in trial.results()["robots"]}
        print(f"{a.robot}: trial {status} at step {trial.step_index}, state hash {trial.state_hash_hex}, deposits {robots}")
        return 0 if status == "done" else 1
    robot = Robot(a.robot, lcm_url=a.lcm_url, secret_file=a.secret_file, reattach=a.wait, log=print)
    status = robot.run(forager.step, on_attach=attached)
    print(f"{a.robot}: {robot.error}")
    return status


if __name__ == "__main__":
    raise SystemExit(main())

"""Supervising a trial from Python: pause, resume, single steps, end (docs/PROTOCOL.md, "Supervisor").

    sup = Supervisor(lcm_url=URL, secret_file="trial/secret")
    sup.wait_for_trial()        # the trial id, from the server's STATUS
    sup.pause(); sup.step(10); sup.resume(); sup.end()

With a secret each message carries the MAC, a random sender id and a number
that rises with every message, so the server can refuse a replay.
"""
import secrets
import time
from typing import Optional

import lcm

from troupe_lcm import supervisor_cmd_t, trial_status_t

from .auth import read_secret, sign
from .wire import decode_or_none


class Supervisor:
    def __init__(self, lcm_url: str = "", channel_prefix: str = "TROUPE", secret_file: Optional[str] = None):
        self.lcm = lcm.LCM(lcm_url)
        self.prefix = channel_prefix
        self.key = read_secret(secret_file) if secret_file else b""
        self.sender = secrets.randbits(63)
        self.sequence = 0
        self.trial_id = 0
        self.status: Optional[trial_status_t] = None
        self.lcm.subscribe(f"{self.prefix}/STATUS", self._on_status)

    def _on_status(self, channel, raw):
        status = decode_or_none(trial_status_t, raw)
        if status is not None:
            self.status, self.trial_id = status, status.header.trial_id

    def wait_for_trial(self, timeout_s: float = 10.0) -> int:
        """Listens for the server's STATUS until it names the trial; returns its id (0: none heard)."""
        until = time.monotonic() + timeout_s
        while self.trial_id == 0 and time.monotonic() < until:
            self.lcm.handle_timeout(50)
        return self.trial_id

    def send(self, action: int, steps: int = 0):
        cmd = supervisor_cmd_t()
        cmd.trial_id, cmd.action, cmd.steps, cmd.object = self.trial_id, action, steps, ""
        self.sequence += 1
        cmd.sender, cmd.sequence = self.sender, self.sequence
        self.lcm.publish(f"{self.prefix}/SUPERVISOR", sign(cmd, self.key).encode())

    def pause(self):
        self.send(supervisor_cmd_t.PAUSE)

    def resume(self):
        self.send(supervisor_cmd_t.RESUME)

    def step(self, steps: int = 1):
        """Advances a paused trial by steps steps."""
        self.send(supervisor_cmd_t.STEP, steps)

    def end(self):
        self.send(supervisor_cmd_t.END_TRIAL)

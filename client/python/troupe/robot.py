"""A troupe robot in Python: attach to a named robot, answer every step, leave.

    from troupe import Robot, Command

    def step(readings):                   # called once per step of readings
        return Command(vx=0.2, va=0.0)    # held until the next command

    raise SystemExit(Robot("robot1", lcm_url=URL).run(step))

Robot.run speaks docs/PROTOCOL.md: it attaches (repeating the request every
250 ms), takes the first DATA of the reply's step, answers each step's
readings with one command, repeats its answer when the server sends a step
again, counts STATUS as hearing the server (a pause is not silence), and
returns the exit status troupe-robot would: 0 when the trial ended, 2 when the
attach was refused, 4 when no server answered, the server fell silent,
detached the robot or began a new trial (with reattach=True it attaches again
instead). Lock-step and real time alike: in real time the newest readings are
answered and older ones dropped.

With secret_file, the server's DATA, STATUS, ATTACH_REPLY and DETACH are taken
only signed with the secret (docs/PROTOCOL.md, "Signed server messages"); what
is not, or is a replay, is dropped and counted in Robot.dropped.
"""
import secrets
import select
import time
from typing import Callable, Optional
from urllib.parse import urlsplit, urlunsplit

import lcm

from troupe_lcm import (attach_reply_t, attach_request_t, detach_t, robot_cmd_t, robot_data_t, trial_status_t)

from .auth import BAD_MAC, TAKEN, UNSIGNED, read_secret, sign, take_signed, verify
from .devices import Attachment, Command, Home, Readings
from .wire import decode_or_none

EXIT_OK, EXIT_FAILURE, EXIT_REFUSED, EXIT_SERVER_GONE = 0, 1, 2, 4
_ATTACH_REPEAT_S = 0.25


def _fresh_nonce() -> int:
    return secrets.randbits(63) or 1


def data_lane_url(base_url: str, lane: int) -> str:
    """The URL of data lane `lane` of a trial whose base URL is udpm://GROUP:PORT?OPTIONS (port + 3 + lane)."""
    parts = urlsplit(base_url)
    if parts.scheme != "udpm" or not 0 <= lane < 256:
        raise ValueError(f"no data lane {lane} for '{base_url}' (a udpm:// URL and a lane in 0..255 are needed)")
    host, _, port = parts.netloc.rpartition(":")
    return urlunsplit((parts.scheme, f"{host}:{int(port) + 3 + lane}", parts.path, parts.query, ""))


class Robot:
    def __init__(self, name: str, lcm_url: str = "", channel_prefix: str = "TROUPE", secret_file: Optional[str] = None,
                 data_lane: Optional[int] = None, silence_s: float = 2.0, attach_timeout_s: float = 10.0,
                 reattach: bool = False, log=None):
        self.name = name
        self.prefix = channel_prefix
        self.silence_s = silence_s
        self.attach_timeout_s = attach_timeout_s
        self.reattach = reattach
        self.log = log or (lambda text: None)
        self.key = read_secret(secret_file) if secret_file else b""
        self.lcm = lcm.LCM(lcm_url)
        self.data_url = data_lane_url(lcm_url, data_lane) if data_lane is not None else ""
        self.data_lcm = lcm.LCM(self.data_url) if self.data_url else None
        self.command_lcm = self.lcm
        # The nonce comes from the operating system, never from a seeded stream, and is drawn afresh
        # for every attachment (docs/PROTOCOL.md, "Attach").
        self.nonce = _fresh_nonce()
        self._mac_refusal = ""  # with a secret: a refusal of the request's MAC heard while attaching
        self._unsigned_replies = 0  # with a secret: replies to this attachment's requests that carried no MAC
        self._status_step = -1  # with a secret: the step of the newest STATUS taken (older ones are replays)
        # With a secret: the server's messages dropped, unsigned, with a MAC that does not verify, or replayed
        # (signed, but of another trial, robot or attachment, or older than one taken).
        self.dropped = {"unsigned": 0, "bad_mac": 0, "replayed": 0}
        self.attachment: Optional[Attachment] = None
        self.error = ""
        self._replies = []
        self._newest: Optional[robot_data_t] = None
        self._last_step = -1
        self._answered_step = -1
        self._last_cmd: Optional[bytes] = None
        self._heard_at = 0.0
        self._over: Optional[int] = None  # set when the attachment ends: an exit status
        self.steps_answered = 0
        self.lcm.subscribe(f"{self.prefix}/ATTACH_REPLY", self._on_reply).set_queue_capacity(4096)
        data_channel = f"{self.prefix}/{name}/DATA"
        self.lcm.subscribe(data_channel, self._on_data)
        if self.data_lcm:
            self.data_lcm.subscribe(data_channel, self._on_data)
        self.lcm.subscribe(f"{self.prefix}/STATUS", self._on_status)
        self.lcm.subscribe(f"{self.prefix}/DETACH", self._on_detach)

    # ---- the loop ----------------------------------------------------------

    def run(self, step: Callable[[Readings], Command], on_attach: Optional[Callable[[Attachment], None]] = None) -> int:
        """Attaches, then calls step(readings) for every step until the trial ends; returns an exit status."""
        while True:
            status = self.attach()
            if status != EXIT_OK:
                return status
            if on_attach:
                on_attach(self.attachment)
            status = self._serve(step)
            if status == EXIT_SERVER_GONE and self.reattach:
                self.log(f"{self.name}: {self.error}; attaching again")
                continue
            return status

    def attach(self) -> int:
        self.attachment, self._over, self._replies = None, None, []
        # With a secret the server takes an ended attachment's nonce never again: each attachment its own.
        self.nonce, self._mac_refusal, self._unsigned_replies = _fresh_nonce(), "", 0
        self._last_step = self._answered_step = -1
        self._newest, self._last_cmd = None, None  # nothing of an earlier attachment carries over
        give_up = time.monotonic() + self.attach_timeout_s
        next_request = 0.0
        while not self._replies:
            now = time.monotonic()
            if now > give_up and self._mac_refusal:
                # Nothing but refusals of the MAC for so long: not someone else's unsigned request, but ours.
                self.error = (f"every attach request was refused for its MAC ({self._mac_refusal}); "
                              "is secret_file the trial's secret?")
                return EXIT_REFUSED
            if now > give_up and self._unsigned_replies:
                self.error = (f"the server's {self._unsigned_replies} attach replies carried no MAC, so none was taken: "
                              "it runs without a trial secret; is secret_file meant for this server?")
                return EXIT_REFUSED
            if now > give_up:
                self.error = "no server answered the attach request"
                return EXIT_SERVER_GONE
            if now >= next_request:
                req = attach_request_t()
                req.robot, req.client_nonce, req.data_url = self.name, self.nonce, self.data_url
                self.lcm.publish(f"{self.prefix}/ATTACH", sign(req, self.key).encode())
                next_request = now + _ATTACH_REPEAT_S
            self._handle(0.05)
        reply = self._replies[0]
        if not reply.accepted:
            self.error = reply.reason
            return EXIT_REFUSED
        self.attachment = Attachment(reply.trial_id, reply.step, reply.mode == attach_reply_t.MODE_LOCKSTEP, reply.time_step_s,
                                     Home(reply.home_x_min_m, reply.home_x_max_m, reply.home_y_min_m, reply.home_y_max_m))
        self.command_lcm = lcm.LCM(reply.command_url) if reply.command_url else self.lcm
        self._status_step = reply.step - 1  # a STATUS may come of the step before the first DATA
        self._heard_at = time.monotonic()
        self.log(f"{self.name}: attached to trial {reply.trial_id} from step {reply.step}")
        return EXIT_OK

    def _serve(self, step: Callable[[Readings], Command]) -> int:
        while self._over is None:
            self._handle(0.05)
            while self._handle(0.0):  # everything queued: in real time only the newest readings count
                pass
            if self._over is not None:
                break
            if self._newest is not None:
                data, self._newest = self._newest, None
                self.send(step(Readings.from_wire(data)), data.header.step)
            elif time.monotonic() - self._heard_at > self.silence_s:
                self.error = f"no word from the server for {self.silence_s:g} s"
                return EXIT_SERVER_GONE
        return self._over

    def send(self, command: Command, step: int):
        if self.attachment is None:  # detached (perhaps by step() itself): nothing to answer
            return
        cmd = robot_cmd_t()
        cmd.header.trial_id, cmd.header.step, cmd.header.robot = self.attachment.trial_id, step, self.name
        cmd.position2d.vx_mps, cmd.position2d.va_radps = float(command.vx), float(command.va)
        cmd.gripper.action = int(command.gripper)
        cmd.behaviour = command.behaviour
        self._last_cmd = sign(cmd, self.key).encode()
        self._answered_step = step
        self.steps_answered += 1
        self.command_lcm.publish(f"{self.prefix}/{self.name}/CMD", self._last_cmd)

    def detach(self, reason: str = "leaving"):
        if self.attachment is None:
            return
        msg = detach_t()
        # The step of the last DATA taken, or the attachment's first when none came yet (PROTOCOL.md, "Leaving").
        step = max(self._last_step, self.attachment.first_step)
        msg.header.trial_id, msg.header.step, msg.header.robot = self.attachment.trial_id, step, self.name
        msg.from_server, msg.reason, msg.client_nonce = False, reason, self.nonce
        self.lcm.publish(f"{self.prefix}/DETACH", sign(msg, self.key).encode())
        self.attachment = None
        self.error = f"detached: {reason}"
        if self._over is None:
            self._over = EXIT_OK  # run() returns: leaving was asked for

    # ---- what arrives --------------------------------------------------------

    def _handle(self, timeout_s: float) -> bool:
        """Waits up to timeout_s for the base URL or the data lane; handles what came. True if anything did."""
        if self.data_lcm is None:
            return self.lcm.handle_timeout(int(timeout_s * 1000)) > 0
        ready, _, _ = select.select([self.lcm, self.data_lcm], [], [], timeout_s)
        for instance in ready:
            instance.handle_timeout(0)
        return bool(ready)

    def _taken(self, verdict) -> bool:
        """Whether a server message, as take_signed heard it, is taken; what is not is counted."""
        if verdict == UNSIGNED or verdict == BAD_MAC:
            self.dropped[verdict] += 1
        return verdict == TAKEN

    def _on_reply(self, channel, raw):
        r, verdict = take_signed(attach_reply_t, raw, self.key)
        # Every process hears every robot's replies: only this attachment's own are counted.
        if r is None or r.robot != self.name or r.client_nonce != self.nonce:
            return
        if not self._taken(verdict):
            if self.attachment is None and verdict == UNSIGNED:
                self._unsigned_replies += 1
            # A server with another secret refuses our request for its MAC, and its refusal fails our check in
            # turn: not acted on, only what attach() tells when nothing else came.
            if self.attachment is None and verdict == BAD_MAC and not r.accepted and r.trial_id == 0:
                self._mac_refusal = r.reason
            return
        if self.attachment is not None:
            return
        if self.key and not r.accepted and r.trial_id == 0:
            # A refusal naming no trial answers a request whose MAC did not verify: ours are signed, so it may
            # answer someone else's unsigned request with our nonce. Keep asking (attach() gives up in time).
            self._mac_refusal = r.reason
            return
        self._replies.append(r)

    def _on_data(self, channel, raw):
        a = self.attachment
        if a is None:
            return
        d, verdict = take_signed(robot_data_t, raw, self.key)
        if not self._taken(verdict):
            return
        if d.header.trial_id != a.trial_id or d.header.robot != self.name or d.header.step < a.first_step:
            if self.key:  # signed by the trial's server, but not for this attachment: sent again by someone else
                self.dropped["replayed"] += 1
            return
        self._heard_at = time.monotonic()
        if d.header.step == self._answered_step and self._last_cmd is not None:
            self.command_lcm.publish(f"{self.prefix}/{self.name}/CMD", self._last_cmd)  # our answer was lost: again
            return
        if d.header.step > self._last_step:
            self._last_step = d.header.step
            self._newest = d
        elif self.key and d.header.step < self._last_step:  # older than readings taken: a replay (or an overtaken resend)
            self.dropped["replayed"] += 1

    def _on_status(self, channel, raw):
        s, verdict = take_signed(trial_status_t, raw, self.key)
        if not self._taken(verdict):
            return
        a = self.attachment
        if a is None:
            return
        if self.key:
            # Signed, but of another trial (one secret, several trials) or older than one taken: a replay.
            # So with a secret a restarted server is noticed by its silence, not by its STATUS.
            if s.header.trial_id != a.trial_id or s.header.step < self._status_step:
                self.dropped["replayed"] += 1
                return
            self._status_step = s.header.step
        if s.header.trial_id != a.trial_id:
            self.error, self._over = "the server started a new trial", EXIT_SERVER_GONE
            return
        self._heard_at = time.monotonic()  # waiting or paused is not silent
        if s.state == trial_status_t.FINISHED:
            self.error, self._over = f"the trial ended ({s.end_reason})", EXIT_OK

    def _on_detach(self, channel, raw):
        a, m = self.attachment, decode_or_none(detach_t, raw)
        if m is None or not m.from_server or m.header.robot != self.name:
            return
        if self.key:
            # Signed in its own mac field, and bound to the attachment by its nonce.
            if m.mac_size == 0 and not m.mac:
                self.dropped["unsigned"] += 1
                return
            if not verify(m, self.key):
                self.dropped["bad_mac"] += 1
                return
            if a is not None and (m.header.trial_id != a.trial_id or m.client_nonce != self.nonce):
                self.dropped["replayed"] += 1
                return
        if a is not None and m.header.trial_id == a.trial_id:
            self.error, self._over = f"detached by the server: {m.reason}", EXIT_SERVER_GONE

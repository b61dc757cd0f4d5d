#!/usr/bin/python3
"""Writes the seed corpora of the message fuzzers (tests/fuzz/corpus/fuzz_*_messages/):
well-formed messages of every type each process accepts, encoded with the
Python types lcm-gen made, behind the byte that picks the type; and the inputs
the fuzzers once crashed on, made again from those messages so that they reach
the decoders for the types as they are now (a seed written for a type since
changed fails at the fingerprint and tests nothing). FuzzSeeds.* checks that the
corpora are what this writes; run it again when a message type changes.

    make_message_seeds.py BUILD_DIR [OUT_DIR]   (OUT_DIR: tests/fuzz/corpus)
"""
import os
import struct
import sys

sys.path.insert(0, os.path.join(sys.argv[1], "proto_lcm", "gen", "python"))
from troupe_lcm import (attach_reply_t, attach_request_t, commands_bundle_t, detach_t, header_t,  # noqa: E402
                        readings_bundle_t, robot_cmd_t, robot_data_t, robot_state_t, supervisor_cmd_t, trial_status_t, world_event_t, world_geometry_t,
                        world_snapshot_t, blobfinder_blob_t)

here = sys.argv[2] if len(sys.argv) > 2 else os.path.join(os.path.dirname(os.path.abspath(__file__)), "corpus")


def header(step=5, robot="robot0"):
    h = header_t()
    h.trial_id, h.step, h.robot = 42, step, robot
    return h


def encoded(message):
    if getattr(message, "mac", None) == "":  # lcm-gen's Python default for a byte array is a str
        message.mac = b""
    return message.encode()


def write_bytes(harness, name, data):
    os.makedirs(os.path.join(here, harness), exist_ok=True)
    with open(os.path.join(here, harness, name), "wb") as f:
        f.write(data)


def write(harness, name, selector, message):
    write_bytes(harness, name, bytes([selector]) + encoded(message))


def replaced(data, old, new):
    """data with the one occurrence of old made new (the same length)."""
    assert data.count(old) == 1 and len(old) == len(new), old
    return data.replace(old, new)


def viewer_frames(*channel_and_bodies):
    """fuzz_viewer_messages' input: each message a length byte (in 8-byte units), a channel byte, its bytes padded."""
    seq = b""
    for channel, body in channel_and_bodies:
        seq += bytes([(len(body) + 7) // 8, channel]) + body + b"\0" * ((8 - len(body) % 8) % 8)
    return seq


def event(kind, **fields):
    e = world_event_t()
    e.header = header(step=3, robot=fields.pop("robot", ""))
    e.kind = kind
    for k, v in fields.items():
        setattr(e, k, v)
    e.pucks_count = len(e.puck_indices)
    return e


def main():
    req = attach_request_t()
    req.robot, req.client_nonce = "robot0", 7
    write("fuzz_server_messages", "attach_request", 0, req)
    req.data_url = "udpm://239.255.76.67:7670?ttl=0"
    write("fuzz_server_messages", "attach_request_lane", 0, req)
    cmd = robot_cmd_t()
    cmd.header = header()
    cmd.position2d.vx_mps, cmd.position2d.va_radps = 0.3, 0.2
    cmd.gripper.action = cmd.gripper.CLOSE
    cmd.behaviour = "random_walk"
    write("fuzz_server_messages", "robot_cmd", 1, cmd)
    # The same command as a datagram on the command lane: LCM's short-message header ("LC02", a sequence number, the channel, NUL).
    write_bytes("fuzz_server_messages", "lane_robot_cmd", bytes([5]) + b"LC02" + (9).to_bytes(4, "big") + b"TROUPE/robot0/CMD\0" + encoded(cmd))
    # Found by the fuzzers: a string whose length is INT_MIN (the robot's name, after fingerprint, trial and step).
    name = struct.pack(">i", len("robot0") + 1) + b"robot0\0"
    write_bytes("fuzz_server_messages", "string-length-int-min",
                bytes([1]) + replaced(encoded(cmd), name, struct.pack(">i", -2**31) + b"robot0\0"))
    bundle = commands_bundle_t()
    for name in ("robot0", "robot1"):
        c = robot_cmd_t()
        c.header = header(robot=name)
        c.position2d.vx_mps, c.position2d.va_radps = 0.3, -0.2
        c.behaviour, c.mac = "random_walk", b""
        bundle.commands.append(c)
    bundle.commands_count = len(bundle.commands)
    write("fuzz_server_messages", "commands_bundle", 6, bundle)
    d = detach_t()
    d.header, d.from_server, d.reason = header(), False, "leaving"
    write("fuzz_server_messages", "detach", 2, d)
    W = world_event_t
    events = {
        "fail_kill": event(W.ROBOT_FAIL, robot="robot1", mode=W.MODE_KILL),
        "join_start_line": event(W.ROBOT_JOIN, robot="robot9", to=W.TO_START_LINE),
        "move_all_random": event(W.PUCK_MOVE, pucks=W.PUCKS_ALL, to=W.TO_RANDOM),
        "add_green": event(W.PUCK_ADD, color=0x00FF00, to=W.TO_POSE, x_m=2.0, y_m=2.0),
        "remove_one": event(W.PUCK_REMOVE, pucks=W.PUCKS_ONE, puck=1),
    }
    for name, e in events.items():
        s = supervisor_cmd_t()
        s.trial_id, s.action, s.event = 42, s.EVENT, e
        write("fuzz_server_messages", "supervisor_" + name, 3, s)
    s = supervisor_cmd_t()
    s.trial_id, s.action, s.object, s.x_m, s.y_m, s.yaw_rad = 42, s.SET_POSE, "robot0", 2.0, 2.0, 1.0
    write("fuzz_server_messages", "supervisor_set_pose", 3, s)
    s.yaw_rad = 1e300  # found by the fuzzers: finite, but infinite as Box2D's float
    write("fuzz_server_messages", "set-pose-huge-yaw", 3, s)
    st = robot_state_t()
    st.header, st.algorithm, st.behaviour, st.network_row = header(), "timer", "homing", 4
    st.values_count, st.value_names, st.values = 1, ["timer_steps"], [800.0]
    write("fuzz_server_messages", "robot_state", 4, st)

    rep = attach_reply_t()
    rep.robot, rep.client_nonce, rep.trial_id, rep.accepted, rep.reason = "robot0", 7, 42, True, ""
    rep.step, rep.mode, rep.time_step_s = 0, rep.MODE_LOCKSTEP, 0.1
    rep.home_x_min_m, rep.home_x_max_m, rep.home_y_min_m, rep.home_y_max_m = 0.0, 1.25, 0.0, 8.75
    write("fuzz_robot_messages", "attach_reply", 0, rep)
    rep.data_url, rep.command_url = "udpm://239.255.76.67:7670?ttl=0", "udpm://239.255.76.67:7668?ttl=0"
    rep.state_url, rep.state_wanted = "udpm://239.255.76.67:7669?ttl=0", True
    write("fuzz_robot_messages", "attach_reply_lanes", 0, rep)
    rep.homes_count = 1
    rep.homes_x_min_m, rep.homes_x_max_m, rep.homes_y_min_m, rep.homes_y_max_m = [7.25], [8.75], [0.0], [1.5]
    write("fuzz_robot_messages", "attach_reply_two_homes", 0, rep)
    data = robot_data_t()
    data.header, data.sim_time_s = header(), 0.5
    data.laser.min_angle_rad, data.laser.max_angle_rad, data.laser.resolution_rad = -1.5708, 1.5708, 0.017453
    data.laser.max_range_m, data.laser.count = 8.0, 181
    data.laser.ranges_m = [0.4 if 80 < i < 100 else 3.0 for i in range(181)]
    data.blobfinder.width, data.blobfinder.height = 320, 240
    for colour, rng in ((0x00FF00, 0.8), (0xFF0000, 1.1)):
        b = blobfinder_blob_t()
        b.color, b.area, b.x, b.y, b.range_m, b.bearing_rad = colour, 120, 150, 200, rng, 0.1
        data.blobfinder.blobs.append(b)
    data.blobfinder.blobs_count = 2
    data.gps.x_m, data.gps.y_m, data.gps.heading_rad = 5.0, 4.0, 3.1
    data.gripper.paddles, data.gripper.lift, data.gripper.beams = 1, 1, 1
    write("fuzz_robot_messages", "robot_data_beam_on", 1, data)
    # Found by the fuzzers: a laser claiming 2^30 ranges in a message of 181.
    laser = struct.pack(">ffffi", data.laser.min_angle_rad, data.laser.max_angle_rad, data.laser.resolution_rad,
                        data.laser.max_range_m, 181)
    write_bytes("fuzz_robot_messages", "huge-array-count", bytes([1]) + replaced(encoded(data), laser, laser[:16] + struct.pack(">i", 2**30)))
    readings = readings_bundle_t()
    readings.trial_id, readings.step = 42, 5
    readings.robots, readings.robots_count = [data, data], 2
    write("fuzz_robot_messages", "readings_bundle", 4, readings)
    d.from_server = True
    write("fuzz_robot_messages", "detach_from_server", 2, d)
    ts = trial_status_t()
    ts.header, ts.state, ts.end_reason = header(robot=""), ts.FINISHED, "all_pucks_home"
    write("fuzz_robot_messages", "status_finished", 3, ts)

    g = world_geometry_t()
    g.header, g.world = header(robot=""), "w"
    g.arena_width_m = g.arena_height_m = 6.0
    g.robots_count, g.robot_names, g.robot_models = 1, ["robot0"], [0]
    g.pucks_count, g.puck_colors = 2, [0xFF0000, 0x0000FF]
    g.walls_count = 0
    g.polygons_count, g.polygon_vertex_counts, g.polygon_vertices_count = 1, [3], 3
    g.polygon_x_m, g.polygon_y_m = [1.0, 2.0, 1.5], [1.0, 1.0, 2.0]
    g.circles_count, g.circle_x_m, g.circle_y_m, g.circle_radius_m = 1, [4.5], [4.5], [0.3]
    g.object_kinds_count, g.object_kind_names, g.object_kind_shapes = 1, ["crate"], [g.OBJECT_BOX]
    g.object_kind_length_m, g.object_kind_width_m, g.object_kind_colors = [0.4], [0.3], [0xFFFF00]
    g.objects_count, g.object_kinds = 1, [0]
    g.homes_count, g.homes_x_min_m, g.homes_x_max_m, g.homes_y_min_m, g.homes_y_max_m = 1, [5.0], [6.0], [0.0], [1.0]
    snap = world_snapshot_t()
    snap.header, snap.robots_count, snap.pucks_count = header(robot=""), 1, 2
    snap.robot_x_m, snap.robot_y_m, snap.robot_yaw_rad = [3.0], [3.0], [0.0]
    snap.robot_status, snap.robot_behaviour, snap.robot_carrying = [1], [0], [-1]
    snap.behaviours_count, snap.behaviour_names = 1, ["homing"]
    snap.puck_x_m, snap.puck_y_m, snap.puck_status = [2.0, 4.0], [2.0, 4.0], [0, 1]
    snap.objects_count, snap.object_x_m, snap.object_y_m, snap.object_yaw_rad = 1, [3.0], [1.5], [0.3]
    geometry = encoded(g)
    write_bytes("fuzz_viewer_messages", "one_of_each",
                viewer_frames((0, geometry), (1, encoded(snap)), (2, encoded(ts)), (3, encoded(data)), (4, encoded(st))))
    # Found by the fuzzers: a geometry claiming 2^30 robots; a robot's name that is not UTF-8; a snapshot
    # at a step near INT64_MIN, then one at a step after it (the rate between them overflowed).
    names = struct.pack(">ii", 1, len("robot0") + 1) + b"robot0\0"
    write_bytes("fuzz_viewer_messages", "huge-array-count",
                viewer_frames((0, replaced(geometry, names, struct.pack(">ii", 2**30, 7) + b"robot0\0")), (1, encoded(snap))))
    write_bytes("fuzz_viewer_messages", "name-not-utf8",
                viewer_frames((0, replaced(geometry, b"robot0\0", b"robo\xff\xfe\0")), (1, encoded(snap))))
    low = world_snapshot_t.decode(encoded(snap))
    low.header.step = -2**63 + 5
    write_bytes("fuzz_viewer_messages", "crash_negative_step", viewer_frames((0, geometry), (1, encoded(low)), (1, encoded(snap))))


if __name__ == "__main__":
    main()

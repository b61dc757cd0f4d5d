#!/usr/bin/env python3
"""Draws worlds/plans/building.png and writes worlds/building.yaml.

A building-sized floor plan for troupe (docs/WORLDS.md "Floor plans"): 50 x 40 m
at 5 cm a pixel (1000 x 800 px). A lobby along the left wall holds the home
strip and the robots; the rest is four bands of four rooms, each room opening
to its neighbours through doorways in every wall, so a robot driving towards
the lobby (as the homing behaviour does) finds a way out of any room.
Only the Python standard library: the PNG is written with zlib and struct.

    python3 tools/worlds/draw_building.py        # rewrites both files
    python3 tools/worlds/draw_building.py --height-m 50 --out-dir /tmp/b   # a 1000 x 1000 px variant elsewhere
"""
import argparse
import pathlib
import random
import struct
import zlib

PX_M = 0.05                 # metres a pixel
WIDTH_M, HEIGHT_M = 50.0, 40.0
WALL_M = 0.3                # wall thickness
LOBBY_M = 6.0               # the lobby's width, along the left wall
BANDS = 4                   # bands of rooms, bottom to top
ROOM_COLUMNS = 4            # rooms in each band
DOOR_M = 2.5                # a doorway's width between rooms and into the lobby
DOOR_ACROSS_M = 2.0         # a doorway's width between bands

W, H = 0, 0  # pixels, set by main


def px(m):
    return round(m / PX_M)


def fill(img, x0_m, y0_m, x1_m, y1_m):
    """Darkens the world rectangle [x0, x1] x [y0, y1] (metres; y up, row 0 at the top)."""
    c0, c1 = max(0, px(x0_m)), min(W, px(x1_m))
    r0, r1 = max(0, H - px(y1_m)), min(H, H - px(y0_m))
    for r in range(r0, r1):
        img[r][c0:c1] = bytes(c1 - c0)


def wall_with_doors(img, vertical, at_m, start_m, end_m, doors):
    """A wall along x = at (vertical) or y = at, from start to end, leaving the (centre, width) doorways open."""
    cuts = sorted((c - w / 2, c + w / 2) for c, w in doors)
    pos = start_m
    for a, b in cuts + [(end_m, end_m)]:
        if a > pos:
            h = WALL_M / 2
            if vertical:
                fill(img, at_m - h, pos, at_m + h, a)
            else:
                fill(img, pos, at_m - h, a, at_m + h)
        pos = max(pos, b)


def draw():
    img = [bytearray(b"\xff" * W) for _ in range(H)]
    # The outer walls, inside the image's edge.
    fill(img, 0, 0, WIDTH_M, WALL_M)
    fill(img, 0, HEIGHT_M - WALL_M, WIDTH_M, HEIGHT_M)
    fill(img, 0, 0, WALL_M, HEIGHT_M)
    fill(img, WIDTH_M - WALL_M, 0, WIDTH_M, HEIGHT_M)
    band_m = HEIGHT_M / BANDS
    room_m = (WIDTH_M - LOBBY_M) / ROOM_COLUMNS
    # Walls between bands, with a doorway in the middle of every room.
    for b in range(1, BANDS):
        doors = [(LOBBY_M + (k + 0.5) * room_m, DOOR_ACROSS_M) for k in range(ROOM_COLUMNS)]
        wall_with_doors(img, False, b * band_m, LOBBY_M, WIDTH_M, doors)
    # Walls between rooms of a band, and the lobby's wall: a doorway in the middle of each room's side.
    for k in range(ROOM_COLUMNS):
        x = LOBBY_M + k * room_m
        doors = [((b + 0.5) * band_m, DOOR_M) for b in range(BANDS)]
        wall_with_doors(img, True, x, 0, HEIGHT_M, doors)
    return img, band_m, room_m


def write_png(img, path):
    raw = b"".join(b"\x00" + bytes(row) for row in img)  # filter 0 on every row
    def chunk(kind, data):
        return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data) & 0xFFFFFFFF)
    ihdr = struct.pack(">IIBBBBB", W, H, 8, 0, 0, 0, 0)  # 8-bit grayscale
    path.write_bytes(b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", ihdr) + chunk(b"IDAT", zlib.compress(raw, 9)) + chunk(b"IEND", b""))


def write_world(path, band_m, room_m):
    rng = random.Random(7)
    lines = [
        f"# A building: {WIDTH_M:g} x {HEIGHT_M:g} m, a lobby along the left wall and sixteen rooms",
        "# in four bands, joined by doorways. Drawn by tools/worlds/draw_building.py",
        "# (which also writes this file); docs/WORLDS.md \"Floor plans\".",
        "# 64 robots start in the lobby; 48 pucks lie in the rooms; home is the lobby's left part.",
        "name: building",
        "time_step_s: 0.1",
        "time_limit_s: 7200",
        "floor_plan:",
        f"  image: plans/building.png   # {W} x {H} px; dark pixels are walls",
        f"  size_m: [{WIDTH_M}, {HEIGHT_M}]",
        f"# No arena: it is the plan's extent, {WIDTH_M:g} x {HEIGHT_M:g} m.",
        f"home: {{x_min_m: {WALL_M}, x_max_m: 3.0, y_min_m: {WALL_M}, y_max_m: {HEIGHT_M - WALL_M}}}",
        "pucks:",
        "  list:",
    ]
    colours = ["red", "green", "blue"] * 16
    rng.shuffle(colours)
    i = 0
    for b in range(BANDS):
        for k in range(ROOM_COLUMNS):
            x0, y0 = LOBBY_M + k * room_m, b * band_m
            for dx, dy in ((0.3, 0.3), (0.7, 0.7), (0.3, 0.7)):  # three pucks a room, off the doorways' lines
                x = x0 + dx * room_m + rng.uniform(-0.5, 0.5)
                y = y0 + dy * band_m + rng.uniform(-0.5, 0.5)
                lines.append(f"    - {{x_m: {x:.2f}, y_m: {y:.2f}, colour: {colours[i]}}}")
                i += 1
    lines.append("robots:")
    n = 0
    for col, x in enumerate((3.8, 4.9)):
        for row in range(32):
            y = 1.0 + row * 1.2 * HEIGHT_M / 40 + (0.6 if col else 0.0)
            lines.append(f"  - {{name: robot{n}, x_m: {x}, y_m: {y:.1f}, heading_deg: 0}}")
            n += 1
    path.write_text("\n".join(lines) + "\n")


def main():
    global W, H, HEIGHT_M
    root = pathlib.Path(__file__).resolve().parents[2]
    ap = argparse.ArgumentParser(description="Draw the building floor plan and write its world file.")
    ap.add_argument("--height-m", type=float, default=HEIGHT_M, help="the building's depth, metres (40)")
    ap.add_argument("--out-dir", type=pathlib.Path, default=root / "worlds", help="where building.yaml and plans/ go")
    args = ap.parse_args()
    HEIGHT_M = args.height_m
    W, H = round(WIDTH_M / PX_M), round(HEIGHT_M / PX_M)
    img, band_m, room_m = draw()
    (args.out_dir / "plans").mkdir(parents=True, exist_ok=True)
    write_png(img, args.out_dir / "plans" / "building.png")
    write_world(args.out_dir / "building.yaml", band_m, room_m)


if __name__ == "__main__":
    main()

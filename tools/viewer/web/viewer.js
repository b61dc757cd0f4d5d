// troupe-view's page: draws what troupe-view sends over its WebSocket (the
// trial's geometry once, then frames) on a canvas, at the display's own pace,
// and sends back what the buttons and clicks ask for. No build step, nothing
// fetched from elsewhere. window.troupe exposes the page's state for tests.
"use strict";

const TRAIL_POINTS = 100;
const RGB = (c) => "#" + (c & 0xffffff).toString(16).padStart(6, "0");

const troupe = {
  geometry: null,     // {arena: [w, h], home: [x0, x1, y0, y1], walls, radii, laser, camera, robots, puck_colors, palette}
  frame: null,        // the latest frame
  util: { t: [], util: [] },
  trails: [],         // per robot, recent [x, y]
  selected: -1,
  drawn: 0,           // frames drawn so far
  drawMs: 0,          // how long the last drawing took
  dirty: true,        // something to draw since the last time
  transform: { scale: 1, ox: 0, oy: 0 },
  socket: null,
  // World (metres) to canvas (CSS pixels).
  toCanvas(x, y) {
    const t = this.transform;
    return [t.ox + t.scale * x, t.oy - t.scale * y];
  },
  // World (metres) to page (CSS pixels), for a screenshot of the page.
  pagePixel(x, y) {
    const r = document.getElementById("arena").getBoundingClientRect();
    const [cx, cy] = this.toCanvas(x, y);
    return [r.left + cx, r.top + cy];
  },
  cmd(message) {
    if (this.socket && this.socket.readyState === WebSocket.OPEN) this.socket.send(JSON.stringify(message));
  },
  seek(step) { this.cmd({ cmd: "seek", step: step }); },
};
window.troupe = troupe;

const $ = (id) => document.getElementById(id);
const arena = $("arena");
const chart = $("chart");

// The run's token, from the address troupe-view printed: without it the page may watch, not control.
const token = new URLSearchParams(location.search).get("token") || "";

function connect() {
  const socket = new WebSocket(`ws://${location.host}/ws` + (token ? `?token=${encodeURIComponent(token)}` : ""));
  troupe.socket = socket;
  let opened = false;
  socket.onopen = () => {
    opened = true;
    socket.send(JSON.stringify({ cmd: "hello" })); sendOptions();
    $("link").textContent = token ? "connected" : "connected (watching only: open the address troupe-view printed to control)";
  };
  socket.onclose = (event) => {
    if (opened) {
      $("link").textContent = event.reason ? `closed: ${event.reason} (retrying)` : "disconnected (retrying)";
    } else {
      // Refused before it opened: say why when the viewer is there to ask.
      fetch("/stats.json").then((r) => r.json()).then((s) => {
        // Pages with the token have places of their own.
        const open = token ? s.control_pages : s.pages - s.control_pages;
        const limit = token ? s.max_control_pages : s.max_pages;
        $("link").textContent = open >= limit
          ? `refused: troupe-view serves at most ${limit} pages ${token ? "with the token" : "without the token"} at once (retrying)`
          : "disconnected (retrying)";
      }).catch(() => { $("link").textContent = "disconnected (retrying)"; });
    }
    setTimeout(connect, 1000);
  };
  socket.onmessage = (event) => {
    const m = JSON.parse(event.data);
    if (m.type === "geometry" && m.known) onGeometry(m);
    else if (m.type === "util") troupe.util = { t: m.t, util: m.util };
    else if (m.type === "frame") onFrame(m);
    else if (m.type === "error") { troupe.lastError = m; $("link").textContent = `refused: ${m.error}`; }
  };
}

function sendOptions() {
  troupe.cmd({ cmd: "lasers", on: $("show-lasers").checked });
  troupe.cmd({ cmd: "select", robot: troupe.selected });
}

function onGeometry(g) {
  troupe.geometry = g;
  troupe.trails = g.robots.map(() => []);
  troupe.util = { t: [], util: [] };
  $("world").textContent = `troupe-view: ${g.world}`;
  const legend = Object.entries(g.palette.behaviours)
    .map(([name, css]) => `<span><i style="background:${css}"></i>${name.replace(/_/g, " ")}</span>`).join("");
  $("legend").innerHTML = legend;
  resize();
  troupe.dirty = true;
}

function onFrame(f) {
  const previous = troupe.frame;
  troupe.frame = f;
  troupe.dirty = true;
  if (f.replay) {
    $("live-controls").hidden = true;
    $("replay-controls").hidden = false;
    if (f.clock) {
      const slider = $("slider");
      slider.min = f.clock.first_step;
      slider.max = f.clock.last_step;
      if (!slider.matches(":active")) slider.value = f.step;
    }
  }
  if (f.robots && troupe.geometry) {
    const jumped = previous && (f.step < previous.step || f.step - previous.step > 500);
    f.robots.x.forEach((x, i) => {
      const trail = troupe.trails[i] || (troupe.trails[i] = []);
      if (jumped) trail.length = 0;
      const last = trail[trail.length - 1];
      if (!last || last[0] !== x || last[1] !== f.robots.y[i]) trail.push([x, f.robots.y[i]]);
      if (trail.length > TRAIL_POINTS) trail.shift();
    });
    if (!f.replay) {
      const u = troupe.util;
      if (!u.t.length || f.t > u.t[u.t.length - 1]) { u.t.push(f.t); u.util.push(f.util); }
    }
  }
  showText(f);
}

function showText(f) {
  $("step").textContent = f.step !== undefined ? f.step : "–";
  $("time").textContent = f.t !== undefined ? f.t.toFixed(1) : "–";
  if (f.replay && f.clock) $("speed").textContent = `${f.clock.speed}× (replay${f.clock.playing ? "" : ", paused"})`;
  else $("speed").textContent = f.steps_per_s ? `${f.steps_per_s} steps/s (${f.realtime_factor}× real time)` : "–";
  $("state").textContent = f.state ? f.state + (f.end_reason ? ` (${f.end_reason})` : "") : (f.replay ? "replay" : "–");
  if (f.home) {
    const total = f.total || ["?", "?", "?"];
    $("counts").innerHTML = `<span>Util_Final <b>${f.util.toFixed(1)}</b></span>` +
      ["red", "green", "blue"].map((c, i) => `<span style="color:${["#d62728", "#2ca02c", "#1f77b4"][i]}">${c} ${f.home[i]}/${total[i]}</span>`).join("");
  }
  showSelected(f.selected);
}

function escapeHtml(t) { return String(t).replace(/[&<>"']/g, (ch) => `&#${ch.charCodeAt(0)};`); }

function yesNo(v) { return v ? '<span class="on">yes</span>' : '<span class="off">no</span>'; }

function showSelected(s) {
  if (!s) { $("selected").innerHTML = ""; $("sel-name").textContent = "(click one)"; return; }
  $("sel-name").textContent = s.name;
  const rows = [];
  if (s.state) {
    const st = s.state;
    rows.push(["behaviour", `<b>${st.behaviour}</b> (${st.algorithm})`]);
    rows.push(["network row", st.network_row < 0 ? "– (a running behaviour kept control)" : st.network_row]);
    for (const [k, v] of Object.entries(st.conditions)) rows.push([k.replace(/_/g, " "), yesNo(v)]);
    rows.push(["puck seen", st.puck_color ? RGB(st.puck_color) : "none"]);
    rows.push(["carrying", st.carried_color ? RGB(st.carried_color) : "nothing known"]);
    // The algorithm's own values, by name: whole numbers as they are, others to three places.
    for (const [name, v] of st.values || [])
      rows.push([escapeHtml(name.replace(/_/g, " ")), typeof v !== "number" ? "–" : Number.isInteger(v) ? v : v.toFixed(3)]);
  } else {
    rows.push(["state", "not published (troupe-robot --no-state)"]);
  }
  if (s.readings) {
    const r = s.readings;
    rows.push(["gps", `(${r.gps[0].toFixed(2)}, ${r.gps[1].toFixed(2)}) ${(r.gps[2] * 180 / Math.PI).toFixed(0)}°`]);
    rows.push(["speed", `${r.speed_mps.toFixed(2)} m/s, ${(r.turn_radps * 180 / Math.PI).toFixed(0)}°/s${r.stall ? ", stalled" : ""}`]);
    rows.push(["laser", `nearest ${r.laser_nearest_m.toFixed(2)} m` + (r.laser_nearest_bearing_rad === null ? "" : ` at ${(r.laser_nearest_bearing_rad * 180 / Math.PI).toFixed(0)}°`)]);
    rows.push(["blobs", r.blobs.length ? r.blobs.map((b) => `${RGB(b.color)} ${b.range_m.toFixed(2)} m ${(b.bearing_rad * 180 / Math.PI).toFixed(0)}°`).join("<br>") : "none"]);
    (r.fiducials || []).forEach((items, k) => rows.push([`fiducial ${k}`, items.length
      ? items.map((it) => `${it.robot ? "robot" : "beacon"} ${it.id} ${it.range_m.toFixed(2)} m ${(it.bearing_rad * 180 / Math.PI).toFixed(0)}°`).join("<br>")
      : "none"]));
    rows.push(["gripper", `paddles ${r.gripper.paddles}, lift ${r.gripper.lift}, beam ${r.gripper.break_beam ? "on" : "off"}, stored ${r.gripper.stored}`]);
  }
  $("selected").innerHTML = "<table>" + rows.map(([k, v]) => `<tr><td>${k}</td><td>${v}</td></tr>`).join("") + "</table>";
}

function resize() {
  const dpr = window.devicePixelRatio || 1;
  arena.width = Math.round(arena.clientWidth * dpr);
  arena.height = Math.round(arena.clientHeight * dpr);
  const g = troupe.geometry;
  if (!g) return;
  const margin = 16;
  const w = arena.clientWidth - 2 * margin, h = arena.clientHeight - 2 * margin;
  const scale = Math.min(w / g.arena[0], h / g.arena[1]);
  troupe.transform = {
    scale: scale,
    ox: margin + (w - scale * g.arena[0]) / 2,
    oy: margin + (h - scale * g.arena[1]) / 2 + scale * g.arena[1],
  };
}

function circle(ctx, x, y, r) { ctx.beginPath(); ctx.arc(x, y, r, 0, 2 * Math.PI); }

// How each device type is drawn: its cones (world_geometry_t.models[].devices[]) filled and outlined.
// A device type without a row is drawn in the last row's grey.
const DEVICE_STYLES = {
  laser: { fill: "rgba(214, 39, 40, 0.04)", line: "rgba(214, 39, 40, 0.25)" },
  blobfinder: { fill: "rgba(148, 103, 189, 0.10)", line: "rgba(148, 103, 189, 0.35)" },
  gripper: { fill: "rgba(44, 160, 44, 0.20)", line: "rgba(44, 160, 44, 0.6)" },
  ranger: { fill: "rgba(255, 127, 14, 0.06)", line: "rgba(255, 127, 14, 0.35)" },
  bumper: { fill: "rgba(23, 190, 207, 0.45)", line: "rgba(23, 190, 207, 0.9)" },
  fiducial: { fill: "rgba(31, 119, 180, 0.06)", line: "rgba(31, 119, 180, 0.45)" },
  other: { fill: "rgba(127, 127, 127, 0.10)", line: "rgba(127, 127, 127, 0.5)" },
};

// A robot's model (radius and devices); the default model's fields for a geometry without models.
function modelOf(g, i) {
  if (g.models && g.models.length) return g.models[(g.robot_models && g.robot_models[i]) || 0];
  return { name: "default", radius_m: g.robot_radius_m, devices: [] };
}

// Every cone of every device of robot i, at its pose (types in skip are left out).
function drawDevices(ctx, g, P, s, x, y, yaw, i, skip) {
  for (const d of modelOf(g, i).devices) {
    if (skip && skip.includes(d.type)) continue;
    const st = DEVICE_STYLES[d.type] || DEVICE_STYLES.other;
    ctx.fillStyle = st.fill; ctx.strokeStyle = st.line; ctx.lineWidth = 0.8;
    for (const [cx, cy, cyaw, fov, rmin, rmax] of d.cones) {
      const ax = x + cx * Math.cos(yaw) - cy * Math.sin(yaw), ay = y + cx * Math.sin(yaw) + cy * Math.cos(yaw);
      const [px, py] = P(ax, ay), a = yaw + cyaw;
      ctx.beginPath();
      ctx.arc(px, py, s * rmax, -a - fov / 2, -a + fov / 2);
      if (rmin > 0) ctx.arc(px, py, s * rmin, -a + fov / 2, -a - fov / 2, true);
      else ctx.lineTo(px, py);
      ctx.closePath(); ctx.fill(); ctx.stroke();
    }
  }
}

// Beacons (world_geometry_t.beacon_*): markers without a body, a small diamond each with its id.
function drawBeacons(ctx, g, P) {
  if (!g.beacons || !g.beacons.length) return;
  ctx.fillStyle = g.palette.beacon || "#1f77b4";
  ctx.font = '10px "DejaVu Sans", sans-serif';
  for (const [id, bx, by] of g.beacons) {
    const [x, y] = P(bx, by), r = 4;
    ctx.beginPath(); ctx.moveTo(x, y - r); ctx.lineTo(x + r, y); ctx.lineTo(x, y + r); ctx.lineTo(x - r, y); ctx.closePath();
    ctx.fill();
    ctx.fillText(String(id), x + r + 1, y - r);
  }
}

// Obstacles, extra homes and movable objects (geometry.obstacles, frame.objects).
function drawHomesAndObstacles(ctx, g, P, s) {
  const o = g.obstacles;
  if (!o) return;
  ctx.fillStyle = g.palette.home;
  for (const [x0, x1, y0, y1] of o.homes) {
    const [hx, hy] = P(x0, y1);
    ctx.fillRect(hx, hy, s * (x1 - x0), s * (y1 - y0));
  }
  ctx.fillStyle = g.palette.obstacle || "#9a9a9a";
  ctx.strokeStyle = g.palette.wall;
  ctx.lineWidth = 1.5;
  for (const poly of o.polygons) {
    if (poly.length < 3) continue;
    ctx.beginPath(); ctx.moveTo(...P(...poly[0]));
    for (const v of poly.slice(1)) ctx.lineTo(...P(...v));
    ctx.closePath(); ctx.fill(); ctx.stroke();
  }
  for (const [cx, cy, r] of o.circles) { circle(ctx, ...P(cx, cy), s * r); ctx.fill(); ctx.stroke(); }
}

function drawObjects(ctx, g, f, P, s) {
  const o = g.obstacles;
  if (!o || !f.objects) return;
  ctx.lineWidth = 1;
  ctx.strokeStyle = "#4d3b1f";
  for (let i = 0; i < f.objects.x.length; i++) {
    const kind = o.object_kinds[o.objects[i] || 0];
    if (!kind) continue;
    ctx.fillStyle = kind.color >= 0 ? RGB(kind.color) : (g.palette.object || "#b08850");
    const [x, y] = P(f.objects.x[i], f.objects.y[i]);
    if (kind.shape === "disc") { circle(ctx, x, y, s * kind.length_m / 2); ctx.fill(); ctx.stroke(); continue; }
    ctx.save(); ctx.translate(x, y); ctx.rotate(-f.objects.yaw[i]);
    ctx.fillRect(-s * kind.length_m / 2, -s * kind.width_m / 2, s * kind.length_m, s * kind.width_m);
    ctx.strokeRect(-s * kind.length_m / 2, -s * kind.width_m / 2, s * kind.length_m, s * kind.width_m);
    ctx.restore();
  }
}

function drawArena() {
  const g = troupe.geometry, f = troupe.frame;
  const ctx = arena.getContext("2d");
  const dpr = window.devicePixelRatio || 1;
  ctx.setTransform(dpr, 0, 0, dpr, 0, 0);
  ctx.fillStyle = "#ffffff";
  ctx.fillRect(0, 0, arena.clientWidth, arena.clientHeight);
  if (!g) return;
  const s = troupe.transform.scale, P = (x, y) => troupe.toCanvas(x, y);
  const pal = g.palette;
  // Home and walls.
  const [hx0, hy1] = P(g.home[0], g.home[3]);
  ctx.fillStyle = pal.home;
  ctx.fillRect(hx0, hy1, s * (g.home[1] - g.home[0]), s * (g.home[3] - g.home[2]));
  // The floor plan's walls: filled rectangles [x_min, y_min, x_max, y_max].
  ctx.fillStyle = pal.wall;
  for (const [x0, y0, x1, y1] of g.floor_plan || []) {
    const [cx, cy] = P(x0, y1);
    ctx.fillRect(cx, cy, s * (x1 - x0), s * (y1 - y0));
  }
  ctx.strokeStyle = pal.wall;
  ctx.lineWidth = 2;
  const [ax, ay] = P(0, g.arena[1]);
  ctx.strokeRect(ax, ay, s * g.arena[0], s * g.arena[1]);
  for (const [x0, y0, x1, y1] of g.walls) {
    ctx.beginPath(); ctx.moveTo(...P(x0, y0)); ctx.lineTo(...P(x1, y1)); ctx.stroke();
  }
  drawHomesAndObstacles(ctx, g, P, s);
  drawBeacons(ctx, g, P);
  if (!f || !f.robots) return;
  drawObjects(ctx, g, f, P, s);
  const R = f.robots, n = R.x.length;
  // Camera cones and laser rays under the bodies.
  if ($("show-cameras").checked) {
    ctx.fillStyle = "rgba(148, 103, 189, 0.10)";
    for (let i = 0; i < n; i++) {
      if (g.models && g.models.length) {  // cameras, grippers and bumpers; the selected robot shows all its devices
        drawDevices(ctx, g, P, s, R.x[i], R.y[i], R.yaw[i], i, ["laser", "ranger", "fiducial"]);
        continue;
      }
      const [x, y] = P(R.x[i], R.y[i]);
      ctx.beginPath(); ctx.moveTo(x, y);
      ctx.arc(x, y, s * g.camera.max_range_m, -R.yaw[i] - g.camera.fov_rad / 2, -R.yaw[i] + g.camera.fov_rad / 2);
      ctx.closePath(); ctx.fill();
    }
  }
  const rays = (i, ranges, every) => {
    // The robot's own laser (its model's mount), or the default model's for a geometry without models.
    const dev = modelOf(g, i).devices.find((d) => d.type === "laser");
    const [cx, cy, cyaw, fov] = dev ? dev.cones[0] : [g.laser.offset_m, 0, 0, g.laser.fov_rad];
    const samples = !dev || (g.robot_models || [])[i] === 0 ? g.laser.samples : (ranges.length - 1) * every + 1;
    const step = fov / Math.max(1, samples - 1), yaw = R.yaw[i] + cyaw;
    const ox = R.x[i] + cx * Math.cos(R.yaw[i]) - cy * Math.sin(R.yaw[i]), oy = R.y[i] + cx * Math.sin(R.yaw[i]) + cy * Math.cos(R.yaw[i]);
    const [x0, y0] = P(ox, oy);
    ctx.beginPath();
    ranges.forEach((r, k) => {
      const a = yaw - fov / 2 + k * every * step;
      ctx.moveTo(x0, y0); ctx.lineTo(...P(ox + r * Math.cos(a), oy + r * Math.sin(a)));
    });
    ctx.stroke();
  };
  if (f.lasers) {
    ctx.strokeStyle = "rgba(214, 39, 40, 0.18)";
    ctx.lineWidth = 0.6;
    f.lasers.forEach((ranges, i) => { if (ranges) rays(i, ranges, f.laser_every); });
  }
  if (troupe.selected >= 0 && troupe.selected < n)  // the selected robot's devices, whatever its model
    drawDevices(ctx, g, P, s, R.x[troupe.selected], R.y[troupe.selected], R.yaw[troupe.selected], troupe.selected, []);
  if (f.selected && f.selected.readings) {
    ctx.strokeStyle = "rgba(214, 39, 40, 0.35)";
    ctx.lineWidth = 0.6;
    rays(f.selected.index, f.selected.readings.laser, 1);
  }
  // Trails.
  if ($("show-trails").checked) {
    ctx.strokeStyle = pal.trail;
    ctx.lineWidth = 1;
    for (const trail of troupe.trails) {
      if (!trail || trail.length < 2) continue;
      ctx.beginPath(); ctx.moveTo(...P(...trail[0]));
      for (const p of trail) ctx.lineTo(...P(...p));
      ctx.stroke();
    }
  }
  // Pucks not home.
  const pr = Math.max(2, s * g.puck_radius_m);
  for (let p = 0; p < f.pucks.x.length; p++) {
    if (f.pucks.status[p] >= 2) continue;  // home, or removed by an event
    ctx.fillStyle = RGB(g.puck_colors[p]);
    circle(ctx, ...P(f.pucks.x[p], f.pucks.y[p]), pr); ctx.fill();
  }
  // Robots.
  const names = $("show-names").checked && (n <= 64 || s > 40);
  ctx.font = `${Math.max(9, Math.min(12, s * g.robot_radius_m))}px "DejaVu Sans", sans-serif`;
  for (let i = 0; i < n; i++) {
    const rr = Math.max(3, s * modelOf(g, i).radius_m);
    const [x, y] = P(R.x[i], R.y[i]);
    const b = R.behaviour[i], name = b >= 0 ? f.behaviours[b] : "";
    ctx.fillStyle = R.status[i] === 1 ? pal.robot : pal.detached;
    circle(ctx, x, y, rr); ctx.fill();
    ctx.strokeStyle = pal.behaviours[name] || pal.other;
    ctx.lineWidth = Math.max(1.5, rr * 0.25);
    ctx.stroke();
    ctx.strokeStyle = pal.wall;
    ctx.lineWidth = 1.5;
    ctx.beginPath(); ctx.moveTo(x, y); ctx.lineTo(x + rr * Math.cos(R.yaw[i]), y - rr * Math.sin(R.yaw[i])); ctx.stroke();
    if (i === troupe.selected) {
      ctx.strokeStyle = "#d62728"; ctx.lineWidth = 1;
      circle(ctx, x, y, rr + 4); ctx.stroke();
    }
    if (names) {
      ctx.fillStyle = pal.wall;
      ctx.fillText(g.robots[i], x + rr + 2, y - rr);
    }
  }
}

function drawChart() {
  const ctx = chart.getContext("2d");
  const w = chart.width, h = chart.height, pad = 24;
  ctx.fillStyle = "#ffffff"; ctx.fillRect(0, 0, w, h);
  ctx.strokeStyle = "#cccccc"; ctx.lineWidth = 1;
  ctx.strokeRect(pad, 4, w - pad - 4, h - pad);
  ctx.fillStyle = "#777777"; ctx.font = "10px sans-serif";
  ctx.fillText("100", 2, 12); ctx.fillText("0", 12, h - pad + 4);
  const u = troupe.util;
  if (!u.t.length) return;
  const tmax = Math.max(u.t[u.t.length - 1], 1);
  ctx.fillText(`${tmax.toFixed(0)} s`, w - 48, h - 6);
  const X = (t) => pad + (w - pad - 4) * t / tmax, Y = (v) => 4 + (h - pad) * (1 - v / 100);
  ctx.strokeStyle = "#1f77b4"; ctx.lineWidth = 1.5;
  ctx.beginPath(); ctx.moveTo(X(u.t[0]), Y(u.util[0]));
  for (let i = 1; i < u.t.length; i++) ctx.lineTo(X(u.t[i]), Y(u.util[i]));
  ctx.stroke();
  if (troupe.frame && troupe.frame.t !== undefined) {
    ctx.strokeStyle = "#d62728";
    ctx.beginPath(); ctx.moveTo(X(troupe.frame.t), 4); ctx.lineTo(X(troupe.frame.t), h - pad + 4); ctx.stroke();
  }
}

// Drawn once per animation frame at most, and only when there is something new:
// a page left open costs nothing while the trial is paused.
let fpsCount = 0, fpsSince = performance.now();
function loop() {
  if (troupe.dirty) {
    troupe.dirty = false;
    const t0 = performance.now();
    drawArena();
    drawChart();
    troupe.drawMs = performance.now() - t0;
    troupe.drawn++;
    fpsCount++;
  }
  const now = performance.now();
  if (now - fpsSince > 1000) {
    $("fps").textContent = (fpsCount * 1000 / (now - fpsSince)).toFixed(0);
    fpsCount = 0; fpsSince = now;
  }
  requestAnimationFrame(loop);
}

arena.addEventListener("click", (e) => {
  const g = troupe.geometry, f = troupe.frame;
  if (!g || !f || !f.robots) return;
  const r = arena.getBoundingClientRect();
  const cx = e.clientX - r.left, cy = e.clientY - r.top;
  let best = -1, bestD = Infinity;
  f.robots.x.forEach((x, i) => {
    const [px, py] = troupe.toCanvas(x, f.robots.y[i]);
    const d = Math.hypot(px - cx, py - cy);
    if (d < bestD) { bestD = d; best = i; }
  });
  troupe.selected = bestD <= Math.max(12, troupe.transform.scale * modelOf(g, best).radius_m * 2) ? best : -1;
  troupe.dirty = true;
  troupe.cmd({ cmd: "select", robot: troupe.selected });
});

$("pause").onclick = () => troupe.cmd({ cmd: "pause" });
$("resume").onclick = () => troupe.cmd({ cmd: "resume" });
$("single").onclick = () => troupe.cmd({ cmd: "step", steps: 1 });
$("end").onclick = () => { if (confirm("End the trial now?")) troupe.cmd({ cmd: "end" }); };
$("play").onclick = () => troupe.cmd({ cmd: "play" });
$("rpause").onclick = () => troupe.cmd({ cmd: "pause" });
$("rstep").onclick = () => troupe.cmd({ cmd: "step" });
$("rspeed").onchange = (e) => troupe.cmd({ cmd: "speed", x: Number(e.target.value) });
$("slider").oninput = (e) => troupe.seek(Number(e.target.value));
$("show-lasers").onchange = sendOptions;
for (const id of ["show-cameras", "show-trails", "show-names"]) $(id).onchange = () => { troupe.dirty = true; };
window.addEventListener("resize", () => { resize(); troupe.dirty = true; });

resize();
connect();
requestAnimationFrame(loop);

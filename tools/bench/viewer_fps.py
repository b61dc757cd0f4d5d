#!/usr/bin/python3
"""How fluid the viewer's page is with many robots: a lock-step trial of N
robots (tools/bench/scale_world.py; one troupe-robot process hosts them all)
watched through the server's monitor URL by troupe-view and a headless
Chromium; for a few seconds, the frames the page drew per second and how long
each took. Prints "key: value" lines (docs/PERFORMANCE.md).

    viewer_fps.py BUILD N [SECONDS]      (run in a network namespace: tools/in_netns.sh)
"""
import os
import subprocess
import sys
import tempfile
import time

build, robots = sys.argv[1], int(sys.argv[2])
seconds = float(sys.argv[3]) if len(sys.argv) > 3 else 5.0
root = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, os.path.join(root, "tests", "viewer"))
import cdp  # noqa: E402

work = tempfile.mkdtemp(prefix="troupe-viewer-fps-")
world = os.path.join(work, "world.yaml")
subprocess.run(["/usr/bin/python3", os.path.join(root, "tools", "bench", "scale_world.py"), str(robots), world], check=True)
url, monitor = "udpm://239.255.76.67:7470?ttl=0", "udpm://239.255.76.68:7471?ttl=0"
log = open(os.path.join(work, "log.txt"), "w")
procs = [
    subprocess.Popen([f"{build}/bin/troupe-view", "--lcm-url", monitor, "--inspect-url", url, "--port", "8470", "--fps", "60"],
                     stdout=log, stderr=log),
    subprocess.Popen([f"{build}/bin/troupe-server", world, "--lcm-url", url, "--monitor-url", monitor, "--snapshot-every", "0",
                      "--snapshot-hz", "60", "--quiet", "--start-wait-ms", "30000"], stdout=log, stderr=log),
    subprocess.Popen([f"{build}/bin/troupe-robot", "--robots", ",".join(f"robot{i}" for i in range(robots)), "--algorithm",
                      "standard", "--lcm-url", url, "--no-state"], stdout=log, stderr=log),
]
browser = None
try:
    time.sleep(1)
    browser = cdp.Browser("http://127.0.0.1:8470/", width=1400, height=900, debug_port=9470)
    browser.wait_for(f"troupe.frame && troupe.frame.robots && troupe.frame.robots.x.length === {robots} && troupe.frame.step > 2",
                     timeout_s=60)
    time.sleep(1)
    drawn0, step0, t0 = browser.evaluate("troupe.drawn"), browser.evaluate("troupe.frame.step"), time.time()
    draw_ms = []
    while time.time() - t0 < seconds:
        time.sleep(0.25)
        draw_ms.append(browser.evaluate("troupe.drawMs"))
    drawn1, step1, t1 = browser.evaluate("troupe.drawn"), browser.evaluate("troupe.frame.step"), time.time()
    pucks = browser.evaluate("troupe.frame.pucks.x.length")
    print(f"viewer_{robots}_robots: {robots}")
    print(f"viewer_{robots}_pucks: {pucks}")
    print(f"viewer_{robots}_page_frames_per_s: {(drawn1 - drawn0) / (t1 - t0):.1f}")
    print(f"viewer_{robots}_draw_ms_median: {sorted(draw_ms)[len(draw_ms) // 2]:.1f}")
    print(f"viewer_{robots}_trial_steps_per_s: {(step1 - step0) / (t1 - t0):.0f}")
finally:
    if browser:
        browser.close()
    for p in procs:
        p.terminate()
    for p in procs:
        try:
            p.wait(timeout=10)
        except subprocess.TimeoutExpired:
            p.kill()

#!/usr/bin/env python3
# How honest the progress line's ETA is: runs a troupe-run experiment command,
# stamps each line it writes to stderr with the wall-clock time since the start,
# and, once it has ended, prints for the lines printed last before 25, 50 and
# 75 % of the run's wall time the ETA they showed against the time really left
# (and what a count of trials would have said). docs/PERFORMANCE.md, "Progress".
#   tools/bench/eta_accuracy.py LOG build/bin/troupe-run --no-plots experiment FILE --out DIR [...]
import subprocess, sys, time, re
if len(sys.argv) < 3:
    sys.exit('usage: eta_accuracy.py LOG COMMAND...  (a troupe-run experiment command line)')
cmd = sys.argv[2:]
out = open(sys.argv[1], 'w')
t0 = time.monotonic()
try:
    p = subprocess.Popen(cmd, stderr=subprocess.PIPE, stdout=subprocess.DEVNULL, text=True, bufsize=1)
except OSError as e:
    sys.exit('eta_accuracy.py: cannot run %s: %s' % (cmd[0], e))
lines = []
for line in p.stderr:
    t = time.monotonic() - t0
    lines.append((t, line.rstrip('\n')))
    out.write('%.2f %s\n' % (t, line.rstrip('\n'))); out.flush()
p.wait()
T = time.monotonic() - t0
def secs(s):
    if s == '?': return None
    m = re.match(r'(\d+)h(\d+)m', s)
    if m: return int(m.group(1))*3600 + int(m.group(2))*60
    m = re.match(r'(\d+)m(\d+)s', s)
    return int(m.group(1))*60 + int(m.group(2))
prog = []
for t, l in lines:
    m = re.search(r'(\d+)/(\d+) done, (\d+) running, (\d+) failed, (.*?) of the work, elapsed (\S+), ETA (\S+)', l)
    if m:
        done, total = int(m.group(1)), int(m.group(2))
        old = t / done * (total - done) if done else None
        prog.append((t, secs(m.group(7)), old, l))
print('total wall %.1f s, exit %d' % (T, p.returncode))
for f in (0.25, 0.5, 0.75):
    cands = [x for x in prog if x[0] <= f * T]
    if not cands: print(f, 'no line'); continue
    t, eta, old, l = cands[-1]
    actual = T - t
    print('at %d %%: line at %.1f s: ETA %s s, actual remaining %.1f s (ratio %s); by trial count %s s | %s' % (
        f*100, t, eta if eta is not None else '?', actual, ('%.2f' % (eta/actual)) if eta is not None else '?', ('%.1f' % old) if old is not None else '?', l))

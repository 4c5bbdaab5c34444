"""Shared helpers for lvmdo benchmarks: repeats, peak RSS, machine info, JSON output."""
import json
import os
import platform
import resource
import statistics
import subprocess
import sys
import time
from pathlib import Path

RESULTS_DIR = Path(__file__).resolve().parent / 'results'


def peak_rss_mb():
    """Peak resident set size of this process so far, MiB (ru_maxrss is KiB on Linux)."""
    rss = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
    return rss / (1024.0 * 1024.0) if sys.platform == 'darwin' else rss / 1024.0


def timed_process(cmd, env=None, cwd=None):
    """Run cmd; (wall seconds, peak RSS MiB of that child alone (wait4), exit code, stdout)."""
    t0 = time.perf_counter()
    proc = subprocess.Popen(cmd, cwd=cwd, env=env, stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, text=True)
    out = proc.stdout.read()
    _, status, usage = os.wait4(proc.pid, 0)
    wall = time.perf_counter() - t0
    return wall, usage.ru_maxrss / 1024.0, os.waitstatus_to_exitcode(status), out


def load_average():
    """The 1, 5 and 15 minute load averages (how busy the shared machine was)."""
    try:
        return list(os.getloadavg())
    except OSError:
        return None


def machine_info():
    """Where the numbers were taken: CPU count, platform, Python and key package versions."""
    info = {'platform': platform.platform(), 'machine': platform.machine(),
            'processor': platform.processor(), 'cpu_count': os.cpu_count(),
            'python': platform.python_version()}
    try:
        with open('/proc/cpuinfo') as f:
            for line in f:
                if line.startswith('model name'):
                    info['cpu'] = line.split(':', 1)[1].strip()
                    break
    except OSError:
        pass
    versions = {}
    for mod in ('numpy', 'scipy', 'openmdao', 'dymos', 'cyipopt', 'casadi'):
        try:
            versions[mod] = __import__(mod).__version__
        except Exception:  # not installed or no __version__
            versions[mod] = None
    info['versions'] = versions
    info['load_average'] = load_average()
    return info


def repeat(fn, n):
    """Call fn() n times; return (median wall seconds, list of seconds, last return value)."""
    times, out = [], None
    for _ in range(n):
        t0 = time.perf_counter()
        out = fn()
        times.append(time.perf_counter() - t0)
    return statistics.median(times), times, out


def child_result(script, name, repeats, cwd):
    """Run ``script --child name --repeats N`` in a fresh process and return the JSON row it
    prints on its ``RESULT `` line, with the 1-minute load average at its start."""
    load = load_average()
    proc = subprocess.run([sys.executable, str(script), '--child', name, '--repeats', str(repeats)],
                          capture_output=True, text=True, cwd=cwd, check=False)
    line = next((ln for ln in proc.stdout.splitlines() if ln.startswith('RESULT ')), None)
    if line is None:
        raise SystemExit(f'{name}: failed\n{proc.stderr[-3000:]}')
    row = json.loads(line[7:])
    row['load_average_1min'] = load[0] if load else None
    return row


def write_results(name, payload):
    """Write payload (plus machine info and a timestamp) to benchmarks/results/<name>.json."""
    RESULTS_DIR.mkdir(parents=True, exist_ok=True)
    doc = {'benchmark': name, 'timestamp': time.strftime('%Y-%m-%dT%H:%M:%S%z'),
           'machine': machine_info(), **payload}
    path = RESULTS_DIR / f'{name}.json'
    path.write_text(json.dumps(doc, indent=2, default=float) + '\n')
    return path

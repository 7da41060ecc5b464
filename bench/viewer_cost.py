#!/usr/bin/env python3
"""What an open viewer page costs a real-time run, in CPU time (issue 15).

Runs `stillslam run --dataset D` in real time, interleaved over the modes
  off    no --viewer
  idle   --viewer, no page open
  page   --viewer and a headless Chromium on the page (software GL: SwiftShader)
and reads, from /proc, every thread's user+sys CPU time of the stillslam process (sampled until
it exits) and the sum over all of Chromium's processes. The tracking thread is the process's
main thread; the viewer's threads are named "viewer-*" (viewer_server.cpp); the rest (loader,
detection, mapping, loop closing, thread pools) are summed as "other". CPU seconds, not wall
time, because the machine may be shared; fps is printed as the run reports it (wall clock).

  bench/viewer_cost.py --binary build/stillslam --runs 3 [--binary /tmp/stillslam_base ...]

Several --binary values are interleaved run by run, so their figures come from the same minutes.
Prints medians over the runs per binary and mode, and writes every run to --json.
Only the standard library: any python3 will do.
"""
import argparse
import json
import os
import re
import signal
import statistics
import subprocess
import sys
import tempfile
import time
import urllib.request

TICKS = os.sysconf("SC_CLK_TCK")
CHROMIUM = "/usr/bin/chromium"


def stat_fields(path):
    """(comm, utime + stime in ticks, ppid) of a /proc stat file, or None when it is gone."""
    try:
        with open(path) as f:
            text = f.read()
    except OSError:
        return None
    comm = text[text.index("(") + 1:text.rindex(")")]
    rest = text[text.rindex(")") + 2:].split()
    # rest[0] is field 3 (state): utime is field 14, stime 15, ppid 4.
    return comm, int(rest[11]) + int(rest[12]), int(rest[1])


class ThreadSampler:
    """The last CPU time seen of each thread of a process (threads that end keep theirs)."""

    def __init__(self, pid):
        self.pid = pid
        self.threads = {}  # tid -> (comm, ticks)

    def sample(self):
        try:
            tids = os.listdir(f"/proc/{self.pid}/task")
        except OSError:
            return
        for tid in tids:
            fields = stat_fields(f"/proc/{self.pid}/task/{tid}/stat")
            if fields:
                self.threads[int(tid)] = fields[:2]

    def seconds_by_group(self):
        groups = {"tracking": 0, "viewer": 0, "other": 0}
        for tid, (comm, ticks) in self.threads.items():
            group = ("tracking" if tid == self.pid else
                     "viewer" if comm.startswith("viewer-") else "other")
            groups[group] += ticks
        groups = {k: v / TICKS for k, v in groups.items()}
        groups["process"] = sum(groups.values())
        return groups


class TreeSampler:
    """The last CPU time seen of each process in a process tree (Chromium's)."""

    def __init__(self, root):
        self.root = root
        self.processes = {}  # pid -> ticks

    def sample(self):
        parents = {}
        for entry in os.listdir("/proc"):
            if entry.isdigit():
                fields = stat_fields(f"/proc/{entry}/stat")
                if fields:
                    parents[int(entry)] = (fields[2], fields[1])
        tree = {self.root}
        grew = True
        while grew:
            grew = False
            for pid, (ppid, _) in parents.items():
                if ppid in tree and pid not in tree:
                    tree.add(pid)
                    grew = True
        for pid in tree:
            if pid in parents:
                self.processes[pid] = parents[pid][1]

    def seconds(self):
        return sum(self.processes.values()) / TICKS


def wait_for_url(log_path, process, timeout_s=120):
    deadline = time.time() + timeout_s
    while time.time() < deadline:
        with open(log_path, errors="replace") as f:
            match = re.search(r"viewer: (http://[0-9.]+:\d+/)", f.read())
        if match:
            return match.group(1)
        if process.poll() is not None:
            return None
        time.sleep(0.05)
    return None


def page_loaded(url):
    try:
        with urllib.request.urlopen(url + "api/info", timeout=2) as response:
            return response.status == 200
    except OSError:
        return False


def one_run(binary, dataset, mode, port, window, extra, work):
    out = tempfile.mkdtemp(prefix=f"viewer_cost_{mode}_", dir=work)
    log_path = os.path.join(out, "log.txt")
    command = [binary, "run", "--dataset", dataset, "--out", out] + extra
    if mode != "off":
        command += ["--viewer", str(port)]
    log = open(log_path, "w")
    process = subprocess.Popen(command, stdout=log, stderr=subprocess.STDOUT)
    threads = ThreadSampler(process.pid)
    browser = None
    tree = None
    try:
        if mode == "page":
            url = wait_for_url(log_path, process)
            if url is None or not page_loaded(url):
                raise RuntimeError(f"{binary}: no viewer URL (see {log_path})")
            profile = tempfile.mkdtemp(prefix="chromium_", dir=work)
            browser = subprocess.Popen(
                [CHROMIUM, "--headless", "--no-sandbox", "--disable-gpu",
                 "--enable-unsafe-swiftshader", "--use-angle=swiftshader",
                 f"--window-size={window}", f"--user-data-dir={profile}",
                 "--remote-debugging-port=0", url],
                stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, start_new_session=True)
            tree = TreeSampler(browser.pid)
        while process.poll() is None:
            threads.sample()
            if tree:
                tree.sample()
            time.sleep(0.2)
        if tree:
            tree.sample()  # the browser's time up to the run's end
    finally:
        if process.poll() is None:
            process.terminate()
            process.wait()
        if browser:
            os.killpg(browser.pid, signal.SIGTERM)
            browser.wait()
        log.close()
    with open(log_path, errors="replace") as f:
        text = f.read()
    if process.returncode != 0:
        raise RuntimeError(f"{binary} failed ({process.returncode}): see {log_path}")
    fps = re.search(r"\| ([0-9.]+) fps", text)
    lost = re.search(r"(\d+) lost", text)
    track = re.search(r"tracking median ([0-9.]+) ms", text)
    publishing = re.search(r"viewer: publishing took ([0-9.]+) ms per frame", text)
    result = {"binary": binary, "mode": mode, "fps": float(fps.group(1)) if fps else None,
              "lost": int(lost.group(1)) if lost else None,
              "track_median_ms": float(track.group(1)) if track else None,
              "publishing_ms": float(publishing.group(1)) if publishing else None,
              "cpu_s": threads.seconds_by_group(),
              "chromium_cpu_s": tree.seconds() if tree else 0.0, "out": out}
    return result


def median(values):
    values = [v for v in values if v is not None]
    return statistics.median(values) if values else float("nan")


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--binary", action="append", help="stillslam binaries (repeatable)")
    parser.add_argument("--dataset", default="../shared/data/bonn_crowd_f000-399")
    parser.add_argument("--runs", type=int, default=3)
    parser.add_argument("--modes", default="off,idle,page")
    parser.add_argument("--port", type=int, default=8797)
    parser.add_argument("--window", default="1400,820", help="the browser's window, W,H")
    parser.add_argument("--work", default=None, help="folder for the runs (default: a temp one)")
    parser.add_argument("--json", default=None, help="write every run's figures here")
    parser.add_argument("extra", nargs="*", help="after --: more `run` arguments (--set K=V)")
    args = parser.parse_args()
    binaries = args.binary or ["build/stillslam"]
    modes = args.modes.split(",")
    if "page" in modes and not os.path.exists(CHROMIUM):
        sys.exit(f"{CHROMIUM} is missing (scripts/install_dependencies.sh installs it)")
    if not os.path.isdir(args.dataset):
        sys.exit(f"{args.dataset}: no such dataset folder")
    work = args.work or tempfile.mkdtemp(prefix="viewer_cost_")
    results = []
    for run in range(args.runs):
        for mode in modes:
            for binary in binaries:
                result = one_run(binary, args.dataset, mode, args.port, args.window, args.extra,
                                 work)
                cpu = result["cpu_s"]
                print(f"run {run + 1} {mode:4} {binary}: {result['fps']} fps, tracking "
                      f"{cpu['tracking']:.2f} s, viewer {cpu['viewer']:.2f} s, other "
                      f"{cpu['other']:.2f} s, chromium {result['chromium_cpu_s']:.2f} s CPU",
                      flush=True)
                results.append(result)
    if args.json:
        with open(args.json, "w") as f:
            json.dump(results, f, indent=2)
    print(f"\nmedians of {args.runs} runs (CPU seconds over the whole run; load average "
          f"{os.getloadavg()[0]:.1f} at the end)")
    print(f"{'binary':32} {'mode':5} {'fps':>6} {'track ms':>8} {'publish ms':>10} "
          f"{'tracking':>8} {'viewer':>7} {'other':>7} {'process':>8} {'chromium':>8}")
    for binary in binaries:
        for mode in modes:
            rows = [r for r in results if r["binary"] == binary and r["mode"] == mode]
            cpu = lambda key: median([r["cpu_s"][key] for r in rows])  # noqa: E731
            print(f"{binary:32} {mode:5} {median([r['fps'] for r in rows]):6.1f} "
                  f"{median([r['track_median_ms'] for r in rows]):8.1f} "
                  f"{median([r['publishing_ms'] for r in rows]):10.3f} "
                  f"{cpu('tracking'):8.2f} {cpu('viewer'):7.2f} {cpu('other'):7.2f} "
                  f"{cpu('process'):8.2f} "
                  f"{median([r['chromium_cpu_s'] for r in rows]):8.2f}")


if __name__ == "__main__":
    main()

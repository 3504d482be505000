"""heliwake.study: the CLI's study folder byte for byte; Ctrl-C stops it cleanly."""

import os
import signal
import subprocess
import sys
import textwrap
import time

import pytest

import heliwake
from conftest import ROOT, run_cli

# A tiny study: two speeds, two configurations (root loci and Table 2 at both speeds, both
# paper speeds), no figures, a short Bode grid. Kept small for the CI budget.
SPEEDS, CONFIGS = "0,20", "off,ht"


def folder(path):
    files = {}
    for d, _, names in os.walk(path):
        for n in names:
            p = os.path.join(d, n)
            files[os.path.relpath(p, path)] = open(p, "rb").read()
    return files


def test_study_is_the_clis(cli, bo105, tmp_path):
    run_cli(cli, "study", bo105, "--speeds", SPEEDS, "--configs", CONFIGS, "--bode-points", "11",
            "--jobs", "2", "--quiet", "--no-figures", "--out", str(tmp_path / "cli"))
    out = heliwake.study(bo105, str(tmp_path / "py"), speeds=[0, 20], configs=["off", "ht"],
                         bode_points=11, jobs=1, figures=False)
    assert out["exit_code"] == 0 and out["failed_points"] == 0
    assert out["computed"] == ["off", "ht"]
    a, b = folder(tmp_path / "cli"), folder(tmp_path / "py")
    a.pop("timing.json")
    b.pop("timing.json")
    assert sorted(a) == sorted(b)
    differ = [k for k in a if a[k] != b[k]]
    assert not differ
    assert not any(k.endswith(".partial") for k in b)


INTERRUPTED = textwrap.dedent("""
    import os, sys
    import heliwake
    out = sys.argv[2]
    print("started", flush=True)
    try:
        heliwake.study(sys.argv[1], out, speeds="0:140:5", jobs=2,
                       figures=False)
    except KeyboardInterrupt as e:
        partial = [os.path.join(d, n) for d, _, ns in os.walk(out) for n in ns
                   if n.endswith(".partial")]
        print("KeyboardInterrupt", e, "partial", len(partial), flush=True)
        # The interpreter is usable afterwards, and a second study is not stopped by the old
        # signal (reports::clear_interrupt): a one-speed, one-configuration study completes.
        r = heliwake.study(sys.argv[1], out + "_again", speeds=[0], configs=["off"],
                           bode_points=2, figures=False)
        print("after", r["exit_code"] == 0 and os.path.exists(out + "_again/study.json"),
              flush=True)
        sys.exit(0)
    print("finished without interruption", flush=True)
    sys.exit(3)
""")


def children(pid):
    """Process ids whose parent is `pid` (from /proc)."""
    out = []
    for d in os.listdir("/proc"):
        if d.isdigit():
            try:
                stat = open(f"/proc/{d}/stat").read()
            except OSError:
                continue
            if int(stat.rsplit(")", 1)[1].split()[1]) == pid:
                out.append(d)
    return out


def test_ctrl_c_stops_the_study(bo105, tmp_path):
    env = dict(os.environ)
    p = subprocess.Popen([sys.executable, "-c", INTERRUPTED, bo105, str(tmp_path / "s")],
                         stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=env)
    assert p.stdout.readline().strip() == "started"
    # Let the workers start their units, then Ctrl-C.
    deadline = time.time() + 60
    while time.time() < deadline and not os.path.isdir(tmp_path / "s" / "configs"):
        time.sleep(0.05)
    time.sleep(1.0)
    workers = children(p.pid)
    p.send_signal(signal.SIGINT)
    out, err = p.communicate(timeout=120)
    # The forked workers are gone too.
    assert workers and not [w for w in workers if os.path.exists(f"/proc/{w}")]
    assert p.returncode == 0, out + err
    assert "KeyboardInterrupt" in out and "partial 0" in out, out + err
    assert "after True" in out
    # No study.json (the study did not finish), no partial file; every file written is complete
    # JSON (the configs already done).
    files = folder(tmp_path / "s")
    assert "study.json" not in files
    assert not any(k.endswith(".partial") for k in files)

#!/usr/bin/python3
"""Fault injection through a tool (issue 16, point 3; docs/cli.md "Inputs and output").

* SIGINT and SIGTERM sent to solve-fluid (a steady Stokes solve of a few seconds) early (at 5 % of
  a whole run timed first), in the middle of the solve (50 %) and as soon as its output temporary
  OUT.h5.tmp.HOST.PID appears: the tool
  dies by the signal and leaves neither OUT.h5 (nor its sidecars) nor any temporary.
* A stale temporary of a dead PID on this host is removed by a later successful run of the same
  output; one of a live PID (this test's own) or of another host is left alone.

Env: FRACFSI_BIN, FRACFSI_TMP."""

import glob
import os
import signal
import socket
import subprocess
import sys
import time
import unittest

sys.dont_write_bytecode = True  # no __pycache__ in the source tree
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import cli_common as cc  # noqa: E402

SOLVE = ["big.h5", "-o", "flow.h5", "--viscosity", "1", "--no-slip", "ymin,ymax", "--pressure", "xmin=1",
         "--pressure", "xmax=0", "--stokes", "--quiet"]


def host_tag():
    """The HOST field of a temporary's name (lib/io/temp_files.cpp): '/' and '.' become '_'."""
    return socket.gethostname().replace("/", "_").replace(".", "_") or "localhost"


def temporaries(d):
    return sorted(glob.glob(os.path.join(d, "*.tmp.*")))


class Signals(cc.ToolTestCase):
    PREFIX = "faults"

    @classmethod
    def setUpClass(cls):
        super().setUpClass()
        r = cc.run("box-mesh", "--quiet", "--size", "1,1", "--cells", "150,150", "-o", "big.h5", cwd=cls.work)
        if r.rc != 0:
            cls._failed = True
            raise RuntimeError(r.describe())
        # the moments are fractions of one whole run on this machine now (its load varies)
        d = os.path.join(cls.work, "timing")
        os.makedirs(d)
        os.symlink(os.path.join(cls.work, "big.h5"), os.path.join(d, "big.h5"))
        t0 = time.perf_counter()
        r = subprocess.run([cc.tool_path("solve-fluid")] + SOLVE, cwd=d, capture_output=True, text=True)
        cls.run_seconds = time.perf_counter() - t0
        if r.returncode != 0:
            cls._failed = True
            raise RuntimeError("solve-fluid failed: " + r.stderr)

    def start(self, d):
        os.symlink(os.path.join(self.work, "big.h5"), os.path.join(d, "big.h5"))
        return subprocess.Popen([cc.tool_path("solve-fluid")] + SOLVE, cwd=d, stdout=subprocess.PIPE,
                                stderr=subprocess.PIPE, text=True)

    def check_killed(self, p, sig, d, when):
        out, err = p.communicate(timeout=cc.TIMEOUT_S)
        self.assertEqual(p.returncode, -sig, "%s at %s: expected death by the signal, got exit %s\n%s" %
                         (signal.Signals(sig).name, when, p.returncode, err))
        left = sorted(set(os.listdir(d)) - {"big.h5"})
        self.assertEqual(left, [], "%s at %s left files behind" % (signal.Signals(sig).name, when))

    def at_time(self, sig, fraction):
        """The signal at `fraction` of a whole run's time (retried if the run was faster this time)."""
        for attempt in range(4):
            seconds = fraction * self.run_seconds / (1 + attempt)
            d = self.subdir("%s_%g_%d" % (signal.Signals(sig).name, fraction, attempt))
            p = self.start(d)
            time.sleep(seconds)
            if p.poll() is None:
                p.send_signal(sig)
                self.check_killed(p, sig, d, "%.2f s (%g of a run)" % (seconds, fraction))
                return
            p.communicate()
        self.fail("solve-fluid ended before %g of its run time in 4 runs: make the box bigger" % fraction)

    def at_temporary(self, sig):
        """Polls for OUT.h5.tmp.* and sends the signal as soon as it exists (retried if missed)."""
        for attempt in range(4):
            d = self.subdir("%s_temporary_%d" % (signal.Signals(sig).name, attempt))
            p = self.start(d)
            seen = False
            while p.poll() is None:
                if any(".tmp." in f for f in os.listdir(d)):
                    p.send_signal(sig)
                    seen = True
                    break
                time.sleep(0.0005)
            if seen:
                self.check_killed(p, sig, d, "the write (temporary present)")
                return
            p.communicate()
        self.fail("never saw solve-fluid's temporary output in 4 runs")

    def test_sigint_early(self):
        self.at_time(signal.SIGINT, 0.05)

    def test_sigterm_early(self):
        self.at_time(signal.SIGTERM, 0.05)

    def test_sigint_mid_solve(self):
        self.at_time(signal.SIGINT, 0.5)

    def test_sigterm_mid_solve(self):
        self.at_time(signal.SIGTERM, 0.5)

    def test_sigint_during_write(self):
        self.at_temporary(signal.SIGINT)

    def test_sigterm_during_write(self):
        self.at_temporary(signal.SIGTERM)


class StaleTemporaries(cc.ToolTestCase):
    PREFIX = "faults_stale"

    def dead_pid(self):
        p = subprocess.Popen(["true"])
        p.wait()
        return p.pid

    def test_stale_of_dead_pid_removed_others_kept(self):
        d = self.subdir("stale")
        host = host_tag()
        dead = self.dead_pid()
        names = {
            "dead": "out.h5.tmp.%s.%d" % (host, dead),
            "dead_sidecar": "out.xdmf.tmp.%s.%d" % (host, dead),
            "live": "out.h5.tmp.%s.%d" % (host, os.getpid()),
            "other_host": "out.h5.tmp.%s.%d" % ("some_other_host", dead),
            "other_output": "other.h5.tmp.%s.%d" % (host, dead),
        }
        for n in names.values():
            with open(os.path.join(d, n), "w") as f:
                f.write("debris\n")
        r = cc.run("box-mesh", "--size", "1,1", "--cells", "2,2", "-o", "out.h5", cwd=d)
        self.assert_exit(r, 0)
        present = set(os.listdir(d))
        self.assertNotIn(names["dead"], present, "the dead PID's temporary must be removed")
        self.assertNotIn(names["dead_sidecar"], present, "the dead PID's temporary sidecar must be removed")
        for k in ("live", "other_host", "other_output"):
            self.assertIn(names[k], present, "the %s temporary must be left alone" % k)
        self.assertIn("out.h5", present)


if __name__ == "__main__":
    unittest.main(verbosity=2)

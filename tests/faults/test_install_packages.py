"""tools/install_packages.sh (used by tools/bootstrap.sh and .ci/run) against
fake dpkg-query, id, sudo and apt-get on PATH: as root and as a sudo user,
apt-get sees DEBIAN_FRONTEND=noninteractive (sudo's env_reset drops an
inherited one) and refreshes the package lists before installing.

Usage: test_install_packages.py REPO_ROOT
"""

import os
import stat
import subprocess
import sys
import tempfile
import unittest

ROOT = None

FAKES = {
    # Installed packages are listed one a line in $FAKE_INSTALLED.
    "dpkg-query": '#!/bin/sh\nfor p; do :; done\ngrep -qx "$p" "$FAKE_INSTALLED" && echo "install ok installed"\n'
                  "exit 0\n",
    "id": '#!/bin/sh\necho "$FAKE_UID"\n',
    # Like sudo's default env_reset: the command runs with a fresh environment.
    "sudo": '#!/bin/sh\necho "sudo $*" >> "$FAKE_LOG"\nexec env -i PATH="$PATH" FAKE_LOG="$FAKE_LOG" "$@"\n',
    "apt-get": '#!/bin/sh\necho "apt-get DEBIAN_FRONTEND=${DEBIAN_FRONTEND:-unset} $*" >> "$FAKE_LOG"\n',
}


def run(uid, installed=()):
    with tempfile.TemporaryDirectory() as scratch:
        bin_dir = os.path.join(scratch, "bin")
        os.mkdir(bin_dir)
        for name, text in FAKES.items():
            path = os.path.join(bin_dir, name)
            with open(path, "w", encoding="ascii") as f:
                f.write(text)
            os.chmod(path, stat.S_IRWXU)
        log, listed = os.path.join(scratch, "log"), os.path.join(scratch, "installed")
        with open(listed, "w", encoding="ascii") as f:
            f.write("".join(p + "\n" for p in installed))
        open(log, "w", encoding="ascii").close()
        env = {"PATH": f"{bin_dir}:/usr/bin:/bin", "FAKE_UID": str(uid), "FAKE_LOG": log, "FAKE_INSTALLED": listed}
        done = subprocess.run([os.path.join(ROOT, "tools", "install_packages.sh"), "clang-14", "cmake"],
                              capture_output=True, text=True, env=env, timeout=60)
        with open(log, encoding="ascii") as f:
            return done, f.read().splitlines()


class InstallPackages(unittest.TestCase):
    def check_apt_calls(self, calls):
        apt = [c for c in calls if c.startswith("apt-get")]
        self.assertEqual(len(apt), 2, calls)
        self.assertEqual(apt[0], "apt-get DEBIAN_FRONTEND=noninteractive update -q")
        self.assertTrue(apt[1].startswith("apt-get DEBIAN_FRONTEND=noninteractive install -y"), apt[1])
        self.assertTrue(apt[1].endswith(" clang-14 cmake"), apt[1])

    def test_as_root_no_sudo(self):
        done, calls = run(0)
        self.assertEqual(done.returncode, 0, done.stderr)
        self.assertFalse([c for c in calls if c.startswith("sudo")], calls)
        self.check_apt_calls(calls)

    def test_as_a_sudo_user_the_frontend_survives_sudo(self):
        done, calls = run(1000)
        self.assertEqual(done.returncode, 0, done.stderr)
        self.assertEqual(len([c for c in calls if c.startswith("sudo")]), 2, calls)
        self.check_apt_calls(calls)

    def test_only_missing_packages_and_nothing_when_all_are_there(self):
        done, calls = run(1000, installed=["cmake"])
        self.assertEqual(done.returncode, 0, done.stderr)
        self.assertTrue(calls[-1].endswith("--no-install-recommends clang-14"), calls)
        done, calls = run(1000, installed=["cmake", "clang-14"])
        self.assertEqual(done.returncode, 0, done.stderr)
        self.assertEqual(calls, [])

    def test_bootstrap_and_ci_install_through_it(self):
        for script in ("tools/bootstrap.sh", ".ci/run"):
            with open(os.path.join(ROOT, script), encoding="utf-8") as f:
                text = f.read()
            self.assertIn("tools/install_packages.sh", text, script)
            self.assertNotIn("apt-get install", text, f"{script} installs around the helper")


if __name__ == "__main__":
    ROOT = sys.argv[1]
    result = unittest.TextTestRunner(verbosity=2).run(unittest.defaultTestLoader.loadTestsFromTestCase(InstallPackages))
    sys.exit(0 if result.wasSuccessful() else 1)

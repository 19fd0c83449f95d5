"""tools/install_mesa.sh (called by tools/bootstrap.sh) against fake apt-get,
apt-cache, dpkg-query and id on PATH and a scratch /etc (RAYTRACE_ETC): on
Debian 12 with Mesa 25.0 offered it enables bookworm-backports when absent,
pins the series and takes only mesa-vulkan-drivers and its libdrm packages
from backports; everywhere else, or when asked, it keeps Debian's Mesa and
says why.

Usage: test_install_mesa.py REPO_ROOT
"""

import os
import stat
import subprocess
import sys
import tempfile
import unittest

ROOT = None

MADISON_BOTH = """\
mesa-vulkan-drivers | 25.0.7-2~bpo12+1 | http://deb.debian.org/debian bookworm-backports/main amd64 Packages
mesa-vulkan-drivers | 22.3.6-1+deb12u2 | http://deb.debian.org/debian bookworm/main amd64 Packages
"""
MADISON_NEWER_SERIES_ONLY = """\
mesa-vulkan-drivers | 25.2.1-1~bpo12+1 | http://deb.debian.org/debian bookworm-backports/main amd64 Packages
mesa-vulkan-drivers | 22.3.6-1+deb12u2 | http://deb.debian.org/debian bookworm/main amd64 Packages
"""

FAKES = {
    # `dpkg-query -W -f='${Version}' P` prints $FAKE_MESA (the installed version)
    # when set; the status query of install_packages.sh says installed then too.
    "dpkg-query": '#!/bin/sh\ncase "$*" in *Version*) [ -n "$FAKE_MESA" ] && printf %s "$FAKE_MESA"; exit 0;; esac\n'
                  '[ -n "$FAKE_MESA" ] && echo "install ok installed"\nexit 0\n',
    "id": "#!/bin/sh\necho 0\n",
    "apt-get": '#!/bin/sh\necho "apt-get $*" >> "$FAKE_LOG"\n',
    "apt-cache": '#!/bin/sh\n[ "$1" = madison ] && cat "$FAKE_MADISON"\nexit 0\n',
}


def run(codename="bookworm", installed="22.3.6-1+deb12u2", madison=MADISON_BOTH, sources="", env_extra=None):
    with tempfile.TemporaryDirectory() as scratch:
        bin_dir, etc = os.path.join(scratch, "bin"), os.path.join(scratch, "etc")
        os.mkdir(bin_dir)
        for d in ("apt/sources.list.d", "apt/preferences.d"):
            os.makedirs(os.path.join(etc, d))
        for name, text in FAKES.items():
            path = os.path.join(bin_dir, name)
            with open(path, "w", encoding="ascii") as f:
                f.write(text)
            os.chmod(path, stat.S_IRWXU)
        with open(os.path.join(etc, "os-release"), "w", encoding="ascii") as f:
            f.write(f"ID=debian\nVERSION_CODENAME={codename}\n")
        with open(os.path.join(etc, "apt", "sources.list"), "w", encoding="ascii") as f:
            f.write(sources)
        log, listing = os.path.join(scratch, "log"), os.path.join(scratch, "madison")
        with open(listing, "w", encoding="ascii") as f:
            f.write(madison)
        open(log, "w", encoding="ascii").close()
        env = {"PATH": f"{bin_dir}:/usr/bin:/bin", "FAKE_LOG": log, "FAKE_MESA": installed or "",
               "FAKE_MADISON": listing, "RAYTRACE_ETC": etc, **(env_extra or {})}
        done = subprocess.run([os.path.join(ROOT, "tools", "install_mesa.sh")], capture_output=True, text=True,
                              env=env, timeout=60)
        files = {}
        for folder, _, names in os.walk(os.path.join(etc, "apt")):
            for n in names:
                with open(os.path.join(folder, n), encoding="ascii") as f:
                    files[os.path.relpath(os.path.join(folder, n), etc)] = f.read()
        with open(log, encoding="ascii") as f:
            return done, f.read().splitlines(), files


class InstallMesa(unittest.TestCase):
    def test_debian_12_gets_the_25_0_series_and_only_its_packages_from_backports(self):
        done, calls, files = run()
        self.assertEqual(done.returncode, 0, done.stderr)
        self.assertIn("Suites: bookworm-backports", files["apt/sources.list.d/bookworm-backports.sources"])
        pin = files["apt/preferences.d/raytrace-mesa"]
        self.assertIn("Package: mesa-vulkan-drivers\nPin: version 25.0.*\nPin-Priority: 990", pin)
        self.assertEqual(calls[0], "apt-get -q update")
        self.assertEqual(calls[1], "apt-get -q install -y --no-install-recommends mesa-vulkan-drivers=25.0.7-2~bpo12+1 "
                                   "libdrm2/bookworm-backports libdrm-amdgpu1/bookworm-backports "
                                   "libdrm-common/bookworm-backports")
        self.assertEqual(len(calls), 2, calls)
        self.assertIn("mesa-vulkan-drivers 25.0.7-2~bpo12+1 from bookworm-backports", done.stdout)

    def test_a_source_that_names_backports_is_kept(self):
        done, _, files = run(sources="deb http://deb.debian.org/debian bookworm-backports main\n")
        self.assertEqual(done.returncode, 0, done.stderr)
        self.assertNotIn("apt/sources.list.d/bookworm-backports.sources", files)

    def test_already_on_the_series_does_nothing(self):
        done, calls, files = run(installed="25.0.7-2~bpo12+1")
        self.assertEqual(done.returncode, 0, done.stderr)
        self.assertEqual(calls, [])
        self.assertEqual(list(files), ["apt/sources.list"])

    def test_opting_out_keeps_debians_mesa(self):
        done, calls, files = run(env_extra={"RAYTRACE_DEBIAN_MESA": "1"})
        self.assertEqual(done.returncode, 0, done.stderr)
        self.assertIn("RAYTRACE_DEBIAN_MESA=1; keeping Debian's Mesa", done.stdout)
        self.assertEqual(calls, [])  # 22.3 is installed: install_packages.sh has nothing to do
        self.assertEqual(list(files), ["apt/sources.list"])

    def test_opting_out_on_a_fresh_machine_installs_debians_mesa(self):
        done, calls, _ = run(installed=None, env_extra={"RAYTRACE_DEBIAN_MESA": "1"})
        self.assertEqual(done.returncode, 0, done.stderr)
        self.assertTrue(calls and calls[-1].endswith(" mesa-vulkan-drivers"), calls)
        self.assertFalse([c for c in calls if "backports" in c or "=" in c], calls)

    def test_another_release_keeps_its_mesa(self):
        done, calls, files = run(codename="trixie")
        self.assertEqual(done.returncode, 0, done.stderr)
        self.assertIn("not Debian 12 (bookworm) but 'trixie'; keeping Debian's Mesa", done.stdout)
        self.assertEqual(calls, [])
        self.assertEqual(list(files), ["apt/sources.list"])

    def test_series_no_longer_offered_keeps_debians_mesa(self):
        done, calls, _ = run(madison=MADISON_NEWER_SERIES_ONLY)
        self.assertEqual(done.returncode, 0, done.stderr)
        self.assertIn("bookworm-backports offers no Mesa 25.0; keeping Debian's Mesa", done.stdout)
        self.assertEqual(calls, ["apt-get -q update"])

    def test_bootstrap_runs_it(self):
        with open(os.path.join(ROOT, "tools", "bootstrap.sh"), encoding="utf-8") as f:
            self.assertIn("tools/install_mesa.sh", f.read())


if __name__ == "__main__":
    ROOT = sys.argv[1]
    result = unittest.TextTestRunner(verbosity=2).run(unittest.defaultTestLoader.loadTestsFromTestCase(InstallMesa))
    sys.exit(0 if result.wasSuccessful() else 1)

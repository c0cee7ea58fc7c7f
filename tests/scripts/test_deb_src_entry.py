#!/usr/bin/env python3
"""scripts/deb-src-entry on made-up apt configurations: it copies Debian's own `deb` source
(URIs, signing key) as a deb-src entry for the codename's main suite, and never a third-party
repository's. Hosts are placeholders under .invalid (reserved, never resolvable).
usage: test_deb_src_entry.py SCRIPT"""
import os
import subprocess
import sys
import tempfile

from checks import check, finish

script = sys.argv[1]


def run(files, codename="bookworm"):
    with tempfile.TemporaryDirectory() as etc:
        os.makedirs(os.path.join(etc, "sources.list.d"))
        for name, text in files.items():
            with open(os.path.join(etc, name), "w") as f:
                f.write(text)
        return subprocess.run([sys.executable, script, "--etc", etc, "--codename", codename],
                              capture_output=True, text=True)



DEBIAN_822 = """Types: deb
# a mirror snapshot, commented out
URIs: http://mirror.invalid/debian
Suites: bookworm bookworm-updates
Components: main
Signed-By: /usr/share/keyrings/debian-archive-keyring.gpg

Types: deb
URIs: http://mirror.invalid/debian-security
Suites: bookworm-security
Components: main
Signed-By: /usr/share/keyrings/debian-archive-keyring.gpg
"""
NODE_822 = """Types: deb
URIs: https://node.invalid/node_20.x
Suites: nodistro
Components: main
Signed-By: /usr/share/keyrings/nodesource.gpg
"""
THIRD_PARTY_BOOKWORM = """Types: deb
URIs: https://vendor.invalid/linux/debian
Suites: bookworm
Components: main
Signed-By: /usr/share/keyrings/vendor.gpg
"""
CLOUD_LIST = "deb https://cloud.invalid/apt cloud-sdk-bookworm main\n"

# The machine's layout: Debian's deb822 file with comments, next to third-party sources.
r = run({"sources.list.d/debian.sources": DEBIAN_822, "sources.list.d/nodesource.sources": NODE_822,
         "sources.list.d/google-cloud-sdk.list": CLOUD_LIST, "sources.list.d/vendor.sources": THIRD_PARTY_BOOKWORM})
check("deb822 exit code", r.returncode == 0, r.stderr)
expected = ("Types: deb-src\nURIs: http://mirror.invalid/debian\nSuites: bookworm\nComponents: main\n"
            "Signed-By: /usr/share/keyrings/debian-archive-keyring.gpg\n")
check("deb822 entry", r.stdout == expected, repr(r.stdout))

# The old one-line sources.list, with and without options, and a deb-src line already there.
r = run({"sources.list": "# comment\ndeb http://mirror.invalid/debian bookworm main contrib\n"
                         "deb-src http://other.invalid/debian bookworm main\n"
                         "deb [arch=amd64 signed-by=/usr/share/keyrings/debian-archive-keyring.gpg] "
                         "http://second.invalid/debian/ bookworm main\n" + CLOUD_LIST})
check("one-line exit code", r.returncode == 0, r.stderr)
check("one-line unsigned entry", "URIs: http://mirror.invalid/debian\n" in r.stdout, r.stdout)
check("one-line signed entry", "URIs: http://second.invalid/debian/\n" in r.stdout and
      "Signed-By: /usr/share/keyrings/debian-archive-keyring.gpg" in r.stdout, r.stdout)
check("one-line: no deb-src copied, no cloud", "other.invalid" not in r.stdout and "cloud" not in r.stdout, r.stdout)

# Only third-party sources, a disabled Debian stanza, another codename or a file apt ignores:
# no entry, a message, exit 1.
for what, files, codename in [
        ("third-party only", {"sources.list.d/n.sources": NODE_822, "sources.list.d/v.sources": THIRD_PARTY_BOOKWORM,
                              "sources.list.d/c.list": CLOUD_LIST}, "bookworm"),
        ("disabled", {"sources.list.d/d.sources": DEBIAN_822.replace("Types: deb\n", "Enabled: no\nTypes: deb\n", 1)
                      .split("\n\n")[0] + "\n"}, "bookworm"),
        ("other codename", {"sources.list.d/d.sources": DEBIAN_822}, "trixie"),
        ("ignored file name", {"sources.list.d/debian.sources.disabled": DEBIAN_822}, "bookworm")]:
    r = run(files, codename)
    check(what + " exit code", r.returncode == 1, f"{r.returncode} {r.stdout!r}")
    check(what + " message", "no apt source for Debian's " + codename in r.stderr, r.stderr)
    check(what + " prints nothing", r.stdout == "", r.stdout)

# An inline (multi-line) Signed-By key cannot be told from a third party's: not copied.
inline = ("Types: deb\nURIs: http://mirror.invalid/debian\nSuites: bookworm\nComponents: main\n"
          "Signed-By: -----BEGIN PGP PUBLIC KEY BLOCK-----\n .\n mQINBGPL0BUBEADmW5NdOOHwPIJlgPu6JDcKw/NZJPR8lsD3K87ZM18gzyQZJD+w\n"
          " -----END PGP PUBLIC KEY BLOCK-----\n")
r = run({"sources.list.d/d.sources": inline})
check("inline key", r.returncode == 1 and r.stdout == "", r.stdout)

finish("deb-src-entry")

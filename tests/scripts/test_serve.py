#!/usr/bin/env python3
"""web/tools/serve.py (scripts/serve's server) and web/tools/font_glyphs.py on a made-up page:
gzip only where the client accepts it (and then exactly the file once decompressed), the
file as is otherwise, application/wasm for the module, Vary set, 404 for a missing file and
for a path outside the folder, --first-visit's total equal to what crossed the socket; the
glyph list holds ASCII, the Ukrainian letters and the sources' own characters, and a
malformed JSON source is refused by name.
usage: test_serve.py TOOLS_DIR"""
import gzip
import http.client
import os
import subprocess
import sys
import tempfile
import time

from checks import check, finish

tools = sys.argv[1]



def get(port, path, accept=None):
    c = http.client.HTTPConnection("127.0.0.1", port, timeout=10)
    c.putrequest("GET", path, skip_accept_encoding=True)
    if accept is not None:
        c.putheader("Accept-Encoding", accept)
    c.endheaders()
    r = c.getresponse()
    body = r.read()
    headers = {k.lower(): v for k, v in r.getheaders()}
    c.close()
    return r.status, headers, body


with tempfile.TemporaryDirectory() as d:
    site = os.path.join(d, "site")
    os.makedirs(site)
    wasm = bytes(range(256)) * 64 + b"\0" * 20000
    files = {"index.html": b"<html>" + b"magcone " * 500 + b"</html>", "magcone.js": b"var x = 1;\n" * 300,
             "magcone.wasm": wasm, "magcone.data": b"font" * 3000}
    for n, b in files.items():
        with open(os.path.join(site, n), "wb") as f:
            f.write(b)
    with open(os.path.join(d, "secret.txt"), "w") as f:
        f.write("outside")
    p = subprocess.Popen([sys.executable, os.path.join(tools, "serve.py"), site, "--port", "0"], stdout=subprocess.PIPE,
                         text=True)
    try:
        line = p.stdout.readline()
        check("serve.py says where it serves", "http://127.0.0.1:" in line, line)
        port = int(line.rsplit(":", 1)[1].strip().rstrip("/"))
        s, h, b = get(port, "/magcone.wasm", "gzip, deflate, br")
        check("wasm: 200", s == 200, s)
        check("wasm: gzip when accepted", h.get("content-encoding") == "gzip", h)
        check("wasm: application/wasm", h.get("content-type") == "application/wasm", h)
        check("wasm: Vary", h.get("vary") == "Accept-Encoding", h)
        check("wasm: the file once decompressed", gzip.decompress(b) == wasm)
        check("wasm: smaller compressed", len(b) < len(wasm), len(b))
        s, h, b = get(port, "/magcone.wasm")
        check("no Accept-Encoding: the file as is", "content-encoding" not in h and b == wasm, h)
        s, h, b = get(port, "/magcone.wasm", "gzip;q=0, br")
        check("gzip;q=0: the file as is", "content-encoding" not in h and b == wasm, h)
        s, h, b = get(port, "/", "gzip")
        check("/ is index.html", s == 200 and gzip.decompress(b) == files["index.html"], s)
        check("html type", h.get("content-type", "").startswith("text/html"), h)
        s, _, _ = get(port, "/missing.js", "gzip")
        check("missing file: 404", s == 404, s)
        s, _, b = get(port, "/../secret.txt")
        check("outside the folder: 404", s == 404 and b"outside" not in b, s)
        s, _, b = get(port, "/%2e%2e/secret.txt")
        check("outside the folder, escaped: 404", s == 404 and b"outside" not in b, s)
    finally:
        p.terminate()
        p.wait(10)
    r = subprocess.run([sys.executable, os.path.join(tools, "serve.py"), site, "--first-visit", "--max-bytes", "100"],
                       capture_output=True, text=True)
    check("--first-visit over the bound: exit 1", r.returncode == 1, r.returncode)
    total = int(r.stdout.strip().splitlines()[-1].split()[2])
    compressed = sum(len(gzip.compress(b, 9, mtime=0)) for b in files.values())
    check("--first-visit: bodies compressed plus headers", compressed < total < compressed + 4 * 400, (total, compressed))
    r = subprocess.run([sys.executable, os.path.join(tools, "serve.py"), os.path.join(d, "nothing")],
                       capture_output=True, text=True)
    check("no page: a message and exit 1", r.returncode == 1 and "no index.html" in r.stderr, r.stderr)

    src = os.path.join(d, "src")
    os.makedirs(src)
    with open(os.path.join(src, "a.cpp"), "w", encoding="utf-8") as f:
        f.write('const char* s = "\u2014 \u03c3";\n')
    with open(os.path.join(src, "l.json"), "w", encoding="utf-8") as f:
        f.write('{"uk": "\\u0457\\u0491"}')
    out = os.path.join(d, "g.txt")
    r = subprocess.run([sys.executable, os.path.join(tools, "font_glyphs.py"), out, src], capture_output=True, text=True)
    check("font_glyphs.py runs", r.returncode == 0, r.stderr)
    codes = {int(l[2:], 16) for l in open(out).read().split()}
    for c in [ord("A"), ord("~"), 0xB0, 0x0456, 0x0457, 0x0491, 0x2014, 0x03C3]:
        check(f"glyph U+{c:04X} listed", c in codes)
    check("no control characters", not any(c < 0x20 for c in codes))
    with open(os.path.join(src, "bad.json"), "w") as f:
        f.write("{not json")
    r = subprocess.run([sys.executable, os.path.join(tools, "font_glyphs.py"), out, src], capture_output=True, text=True)
    check("malformed JSON: refused by name", r.returncode != 0 and "bad.json" in r.stderr, r.stderr)

finish("serve.py and font_glyphs.py")

#!/usr/bin/env python3
"""Static file server for the page: the repository root, no caching (so a rebuilt wasm is picked up).

    python3 scripts/serve.py [--port 8000] [--bind 127.0.0.1] [--port-file FILE]

With --port 0 the OS picks a free port; --port-file receives the port number once listening.
"""
import argparse
import functools
import http.server
import os
import sys


class Handler(http.server.SimpleHTTPRequestHandler):
    extensions_map = {
        **http.server.SimpleHTTPRequestHandler.extensions_map,
        ".wasm": "application/wasm",
        ".js": "text/javascript",
        ".mjs": "text/javascript",
    }

    def end_headers(self):
        self.send_header("Cache-Control", "no-store")
        super().end_headers()

    def log_message(self, fmt, *args):
        if os.environ.get("SERVE_QUIET"):
            return
        super().log_message(fmt, *args)


def main():
    root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    ap = argparse.ArgumentParser()
    ap.add_argument("--port", type=int, default=8000)
    ap.add_argument("--bind", default="127.0.0.1")
    ap.add_argument("--port-file")
    a = ap.parse_args()
    handler = functools.partial(Handler, directory=root)
    with http.server.ThreadingHTTPServer((a.bind, a.port), handler) as httpd:
        port = httpd.server_address[1]
        if a.port_file:
            with open(a.port_file + ".tmp", "w") as f:
                f.write(f"{port}\n")
            os.replace(a.port_file + ".tmp", a.port_file)
        print(f"Serving {root} at http://{a.bind}:{port}/  (Ctrl-C to stop)", flush=True)
        try:
            httpd.serve_forever()
        except KeyboardInterrupt:
            pass
    return 0


if __name__ == "__main__":
    sys.exit(main())

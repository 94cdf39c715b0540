"""Serves the project root (or --root DIR) as static files on 127.0.0.1 (the
demo, and the browser tests). Plain http.server with the wasm MIME type and
no caching. Usage: serve.py [PORT] [-q] [--root DIR]"""
import functools
import http.server
import sys


class Handler(http.server.SimpleHTTPRequestHandler):
    extensions_map = {**http.server.SimpleHTTPRequestHandler.extensions_map,
                      ".wasm": "application/wasm", ".js": "text/javascript", ".mjs": "text/javascript"}

    def end_headers(self):
        self.send_header("Cache-Control", "no-store")
        super().end_headers()

    def log_message(self, format, *args):
        if "-q" not in sys.argv:
            super().log_message(format, *args)


if __name__ == "__main__":
    port = int(sys.argv[1]) if len(sys.argv) > 1 and sys.argv[1].isdigit() else 8080
    directory = sys.argv[sys.argv.index("--root") + 1] if "--root" in sys.argv else None
    server = http.server.ThreadingHTTPServer(("127.0.0.1", port), functools.partial(Handler, directory=directory))
    print(f"beam-observer demo on http://127.0.0.1:{port}/", flush=True)
    server.serve_forever()

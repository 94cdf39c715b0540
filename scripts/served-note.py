#!/usr/bin/env python3
"""Puts a note at the top of a built Observable notebook page saying that it
must be served over http (a browser opening it from disk blocks its
modules, and the page would show nothing of the notebook); a classic inline
script, which also runs from file://, removes the note where the page is
served. Idempotent."""
import sys

NOTE = (
    '<div id="bo-served-note" role="alert" style="margin:8px 0;padding:8px 12px;border:2px solid #b3261e;'
    'border-radius:6px;background:#fdecea;color:#5c1010;font:15px/1.5 system-ui,sans-serif">'
    "This notebook must be served, not opened from disk: browsers block its modules on file:// and show nothing of it. "
    "In this folder run <code>python3 -m http.server 8000</code> and open <code>http://localhost:8000/</code>.</div>"
    '<script>if (location.protocol !== "file:") document.getElementById("bo-served-note").remove();</script>'
)

path = sys.argv[1]
with open(path, encoding="utf-8") as f:
    html = f.read()
if 'id="bo-served-note"' not in html:
    if "<body>" not in html:
        sys.exit(f"{path}: no <body> to put the note in")
    html = html.replace("<body>", "<body>" + NOTE, 1)
    with open(path, "w", encoding="utf-8") as f:
        f.write(html)

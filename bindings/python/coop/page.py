"""The parts of coop's self-contained HTML pages (the report of a results folder, of a sweep, of
an analysis): the style sheet and images embedded as data URIs, so that a page opened from disk
fetches nothing."""

import base64
from pathlib import Path

MIME = {".png": "image/png", ".gif": "image/gif", ".jpg": "image/jpeg", ".svg": "image/svg+xml"}

CSS = """
body { font-family: system-ui, -apple-system, "Segoe UI", Helvetica, Arial, sans-serif;
       margin: 1.5em auto; max-width: 1350px; padding: 0 1em; color: #222; }
h1 { font-size: 1.5em; margin-bottom: 0.2em; }
h2 { font-size: 1.2em; margin-top: 1.6em; border-bottom: 1px solid #ccc; }
figure { margin: 1em 0; }
figure img { max-width: 100%; height: auto; border: 1px solid #eee; }
figcaption { font-size: 0.9em; color: #555; }
table { border-collapse: collapse; font-size: 0.8em; }
.scroll { overflow-x: auto; }
th, td { border: 1px solid #ccc; padding: 0.3em 0.5em; text-align: right; white-space: nowrap; }
th { background: #f3f3f3; }
th:first-child { text-align: left; }
td.name { text-align: left; font-weight: 600; }
.ctrl { font-weight: normal; color: #555; font-size: 0.9em; }
.swatch { display: inline-block; width: 0.9em; height: 0.9em; margin-right: 0.4em;
          vertical-align: -0.1em; border-radius: 2px; }
pre { background: #f7f7f7; border: 1px solid #ddd; padding: 0.8em; overflow-x: auto;
      font-size: 0.8em; }
#status { font-size: 0.9em; padding: 0.3em 0.6em; display: inline-block; border-radius: 3px;
          background: #eee; }
#status.ok { background: #e3f4e3; color: #185c18; }
#status.bad { background: #fbe3e3; color: #8a1616; }
.meta { color: #555; font-size: 0.9em; }
.failed { color: #8a1616; }
#health { margin: 0.8em 0; }
.healthy { color: #185c18; }
.unhealthy { border-left: 4px solid #8a1616; padding-left: 0.8em; color: #8a1616; }
.unhealthy td.what { text-align: left; white-space: normal; }
"""


def data_uri(path):
    """The file at ``path`` as a ``data:<mime>;base64,...`` string."""
    path = Path(path)
    mime = MIME.get(path.suffix.lower(), "application/octet-stream")
    return f"data:{mime};base64," + base64.b64encode(path.read_bytes()).decode("ascii")

#!/usr/bin/python3
"""Checks a report.html: well-formed (every tag closed in order), no script
element and no event-handler attribute, no http(s) URL anywhere, every
href/src a relative link to a file or folder that exists, the figures of a
summary.json in its text, and given texts shown literally.

  report_check.py PAGE [--summary summary.json] [--literal TEXT]... [--has TEXT]...
  report_check.py --self-test   (planted faults are found; a good page passes)
Exit 0 when every check passes, 1 with the failures listed."""
import html.parser
import json
import os
import sys
import tempfile
import urllib.parse

VOID = {"area", "base", "br", "col", "embed", "hr", "img", "input", "link", "meta", "source", "track", "wbr"}


class Page(html.parser.HTMLParser):
    def __init__(self):
        super().__init__(convert_charrefs=True)
        self.stack, self.faults, self.links, self.text = [], [], [], []

    def handle_starttag(self, tag, attrs):
        if tag == "script":
            self.faults.append("a <script> element at line %d" % self.getpos()[0])
        for k, v in attrs:
            if k.startswith("on"):
                self.faults.append("an event handler %s= at line %d" % (k, self.getpos()[0]))
            if k in ("href", "src"):
                self.links.append(v or "")
        if tag not in VOID:
            self.stack.append((tag, self.getpos()[0]))

    def handle_startendtag(self, tag, attrs):
        self.handle_starttag(tag, attrs)
        if tag not in VOID:
            self.stack.pop()

    def handle_endtag(self, tag):
        if tag in VOID:
            return
        if not self.stack or self.stack[-1][0] != tag:
            self.faults.append("</%s> at line %d closes %s" % (tag, self.getpos()[0],
                                                               "<%s> of line %d" % self.stack[-1] if self.stack else "nothing"))
            return
        self.stack.pop()

    def handle_data(self, data):
        if self.stack and self.stack[-1][0] in ("style", "title"):
            return
        self.text.append(data)


def figures(summary):
    """The figures a run page must show, as it prints them (%.5g)."""
    with open(summary) as f:
        s = json.load(f)
    return ["%.5g" % s[k] for k in ("E_w_J_per_kg_s", "power_W", "torque_Nm") if isinstance(s.get(k), (int, float))]


def check(page, summary=None, literal=(), has=()):
    faults = []
    with open(page, encoding="utf-8") as f:
        src = f.read()
    p = Page()
    p.feed(src)
    p.close()
    faults += p.faults
    if p.stack:
        faults.append("never closed: %s" % ", ".join("<%s> of line %d" % t for t in p.stack))
    if not src.lstrip().lower().startswith("<!doctype html>"):
        faults.append("no <!DOCTYPE html>")
    low = src.lower()
    for scheme in ("http://", "https://"):
        if scheme in low:
            faults.append("an %s URL in the source" % scheme)
    base = os.path.dirname(os.path.abspath(page))
    for link in p.links:
        u = urllib.parse.urlsplit(link)
        if u.scheme or u.netloc or link.startswith("/") or not link:
            faults.append("not a relative link: %r" % link)
            continue
        target = os.path.join(base, urllib.parse.unquote(u.path))
        if not os.path.exists(target):
            faults.append("links to a missing file: %r" % link)
        elif not os.path.realpath(target).startswith(os.path.realpath(base) + os.sep):
            faults.append("links outside its folder: %r" % link)
    text = "".join(p.text)
    wanted = list(has) + (figures(summary) if summary else [])
    for t in wanted:
        if t not in text:
            faults.append("the text lacks %r" % t)
    for t in literal:
        if t not in text:
            faults.append("%r is not shown as text" % t)
    return faults, len(p.links)


def self_test():
    good = ('<!DOCTYPE html>\n<html><head><meta charset="utf-8"><title>t</title></head><body>'
            '<p>E_w 953.24 &lt;script&gt;</p><img src="a.png"><a href="a%20b.csv">x</a></body></html>\n')
    bad = {
        "unclosed": good.replace("</p>", ""),
        "crossed": good.replace("<p>E_w", "<p><b>E_w").replace("</p>", "</p></b>"),
        "script": good.replace("<p>", "<p><script>alert(1)</script>"),
        "handler": good.replace('<img src="a.png">', '<img src="a.png" onerror="alert(1)">'),
        "network": good.replace('src="a.png"', 'src="https://example.org/a.png"'),
        "missing": good.replace('a.png', 'b.png'),
        "outside": good.replace('a.png', '../a.png'),
        "figure": good.replace("953.24", "953.25"),
        "literal": good.replace("&lt;script&gt;", "script"),
    }
    with tempfile.TemporaryDirectory() as d:
        for name in ("a.png", "a b.csv"):
            open(os.path.join(d, name), "w").close()
        sub = os.path.join(d, "sub")
        os.mkdir(sub)
        open(os.path.join(d, "a.png"), "w").close()
        fails = 0
        for label, text in [("good", good)] + list(bad.items()):
            page = os.path.join(sub if label == "outside" else d, "report.html")
            if label == "outside":
                open(os.path.join(sub, "x"), "w").close()
            with open(page, "w") as f:
                f.write(text)
            faults, _ = check(page, literal=["<script>"], has=["953.24"])
            found = bool(faults)
            if found != (label != "good"):
                print("self-test FAIL: %s page %s" % (label, "flagged: %s" % faults if found else "passed"))
                fails += 1
            else:
                print("self-test ok   %s page %s" % (label, "flagged: %s" % faults[0] if found else "passes"))
    return 1 if fails else 0


def main(argv):
    if argv[1:] == ["--self-test"]:
        return self_test()
    page, summary, literal, has = argv[1], None, [], []
    i = 2
    while i < len(argv):
        opt, val = argv[i], argv[i + 1]
        if opt == "--summary":
            summary = val
        elif opt == "--literal":
            literal.append(val)
        elif opt == "--has":
            has.append(val)
        else:
            print("unknown option %s" % opt)
            return 2
        i += 2
    faults, links = check(page, summary, literal, has)
    for f in faults:
        print("  %s: %s" % (page, f))
    if not faults:
        print("  %s: well-formed, %d links to existing files, no script, nothing from the network" % (page, links))
    return 1 if faults else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))

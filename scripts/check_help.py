#!/usr/bin/env python3
"""Checks the plugin's compiled Qt help (the pages that the Properties panel's "?" button opens):
every source, reader and filter of Plugin/*.xml has its page in DTIFibers.qch, and the page
shows the proxy's documentation and every user-visible property label.

    scripts/check_help.py <build>/main/Plugin/paraview_help/DTIFibers.qch

ctest runs it as Docs.Help. A .qch is an SQLite file whose pages are qCompress'ed (4-byte
length + zlib)."""
import glob
import os
import re
import sqlite3
import sys
import xml.etree.ElementTree as ET
import zlib

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import property_reference  # noqa: E402  (same notion of "user-visible" and of a label)

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def pages(qch):
    db = sqlite3.connect(qch)
    rows = db.execute("SELECT n.Name, d.Data FROM FileNameTable n JOIN FileDataTable d "
                      "ON n.FileId = d.Id WHERE d.Data IS NOT NULL")
    return {name: zlib.decompress(data[4:]).decode("utf-8", "replace") for name, data in rows}


def words(text):
    return re.sub(r"\s+", " ", re.sub(r"<[^>]+>", " ", text)).strip()


def main():
    if len(sys.argv) != 2 or not os.path.exists(sys.argv[1]):
        print(__doc__)
        return 2
    html = {name: words(text) for name, text in pages(sys.argv[1]).items()}
    problems, checked = [], 0
    for path in sorted(glob.glob(os.path.join(ROOT, "Plugin", "*.xml"))):
        for group in ET.parse(path).getroot().iter("ProxyGroup"):
            if group.get("name") not in ("sources", "filters"):
                continue
            for proxy in group:
                if proxy.tag not in ("SourceProxy", "ReaderProxy"):
                    continue
                page = "%s.%s.html" % (group.get("name"), proxy.get("name"))
                checked += 1
                if page not in html:
                    problems.append("%s: no help page %s" % (os.path.basename(path), page))
                    continue
                doc = words(property_reference.text_of(proxy))
                if doc[:60] not in html[page]:
                    problems.append("%s: the proxy's documentation is missing" % page)
                for prop in proxy:
                    if (prop.tag not in property_reference.PROPERTY_TAGS
                            or property_reference.is_internal(prop)):
                        continue
                    # The help shows the XML label, or the bare name where there is none.
                    label = prop.get("label") or prop.get("name")
                    if label not in html[page]:
                        problems.append("%s: property %s is missing" % (page, label))
    for p in problems:
        print("help: " + p)
    print("%d proxies checked against %d help pages" % (checked, len(html)))
    return 1 if problems or not checked else 0


if __name__ == "__main__":
    sys.exit(main())

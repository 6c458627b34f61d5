#!/usr/bin/env python3
"""Generates docs/property-reference.md from the server-manager XML in Plugin/, and checks that
every proxy and every user-visible property is documented, and that every proxy in a menu has
an icon that Plugin/Icons/DTIFibers.qrc compiles in.

    scripts/property_reference.py            # rewrite docs/property-reference.md
    scripts/property_reference.py --check    # exit 1 if a doc is missing or the file is stale

ctest runs the --check form (test Docs.PropertyReference), so the reference cannot fall behind
the XML and no property ships without its documentation string.
"""
import glob
import os
import re
import sys
import xml.etree.ElementTree as ET

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
OUTPUT = os.path.join(ROOT, "docs", "property-reference.md")
PROPERTY_TAGS = ("IntVectorProperty", "DoubleVectorProperty", "StringVectorProperty",
                 "InputProperty", "ProxyProperty", "IdTypeVectorProperty")
PROXY_TAGS = ("SourceProxy", "ReaderProxy", "WriterProxy", "RepresentationProxy", "Proxy")


def text_of(element):
    doc = element.find("Documentation")
    if doc is None:
        return ""
    return re.sub(r"\s+", " ", "".join(doc.itertext())).strip()


def domain_of(prop):
    parts = []
    for d in prop:
        if d.tag == "EnumerationDomain":
            parts.append(", ".join("%s = %s" % (e.get("value"), e.get("text"))
                                   for e in d.findall("Entry")))
        elif d.tag == "BooleanDomain":
            parts.append("on/off")
        elif d.tag in ("IntRangeDomain", "DoubleRangeDomain"):
            lo, hi = d.get("min"), d.get("max")
            parts.append("range [%s, %s]" % (lo if lo is not None else "", hi if hi is not None else ""))
        elif d.tag == "ArrayListDomain":
            parts.append("an array of the input")
        elif d.tag in ("DataTypeDomain",):
            parts.append(", ".join(t.get("value") for t in d.findall("DataType")))
    return "; ".join(p for p in parts if p)


def is_internal(prop):
    return prop.get("panel_visibility") == "never" or prop.get("is_internal") == "1"


def icon_resources():
    """Resource paths (":/prefix/file") that the plugin's .qrc compiles in, for files that exist
    and parse as XML (SVG)."""
    qrc = os.path.join(ROOT, "Plugin", "Icons", "DTIFibers.qrc")
    resources = set()
    for res in ET.parse(qrc).getroot().iter("qresource"):
        for f in res.iter("file"):
            path = os.path.join(os.path.dirname(qrc), f.text.strip())
            if os.path.exists(path) and ET.parse(path).getroot().tag.endswith("svg"):
                resources.add(":%s/%s" % (res.get("prefix").rstrip("/"), f.text.strip()))
    return resources


def collect():
    proxies, missing = [], []
    icons = icon_resources()
    for path in sorted(glob.glob(os.path.join(ROOT, "Plugin", "*.xml"))):
        tree = ET.parse(path)
        for group in tree.getroot().iter("ProxyGroup"):
            for proxy in group:
                if proxy.tag not in PROXY_TAGS:
                    continue
                name = proxy.get("name")
                where = "%s (%s)" % (name, os.path.basename(path))
                if not text_of(proxy) and proxy.tag != "Proxy":
                    missing.append("proxy " + where)
                for menu in proxy.iter("ShowInMenu"):
                    if menu.get("icon") not in icons:
                        missing.append("menu icon of %s: %r is not an SVG in DTIFibers.qrc"
                                       % (where, menu.get("icon")))
                rows = []
                for prop in proxy:
                    if prop.tag not in PROPERTY_TAGS or is_internal(prop):
                        continue
                    doc = text_of(prop)
                    if not doc:
                        missing.append("property %s.%s" % (where, prop.get("name")))
                    label = prop.get("label") or re.sub(r"([a-z0-9])([A-Z])", r"\1 \2",
                                                        prop.get("name"))
                    if prop.get("panel_visibility") == "advanced":
                        label += " *(advanced: gear button)*"
                    rows.append((prop.get("name"), label,
                                 prop.get("default_values") or "", domain_of(prop), doc))
                proxies.append((group.get("name"), name, proxy.get("label") or name,
                                text_of(proxy), os.path.basename(path), rows))
    return proxies, missing


def render(proxies):
    out = ["# Property reference", "",
           "Generated from the server-manager XML in `Plugin/` by "
           "`scripts/property_reference.py`; do not edit by hand. In pvpython the property "
           "names are those of the first column (`proxy.Name = value`).", ""]
    for group, name, label, doc, file_name, rows in proxies:
        out += ["## %s (`%s`, group `%s`)" % (label, name, group), "",
                "Defined in `Plugin/%s`. %s" % (file_name, doc), ""]
        if rows:
            out += ["| property | label | default | values | documentation |",
                    "|---|---|---|---|---|"]
            for r in rows:
                out.append("| `%s` | %s | %s | %s | %s |" % tuple(c.replace("|", "\\|") for c in r))
            out.append("")
    return "\n".join(out)


def main():
    proxies, missing = collect()
    text = render(proxies)
    if "--check" in sys.argv:
        ok = True
        for m in missing:
            print("undocumented: " + m)
            ok = False
        current = open(OUTPUT).read() if os.path.exists(OUTPUT) else ""
        if current != text:
            print("docs/property-reference.md is stale: run scripts/property_reference.py")
            ok = False
        print("%d proxies checked" % len(proxies))
        return 0 if ok else 1
    for m in missing:
        print("warning: undocumented " + m)
    with open(OUTPUT, "w") as f:
        f.write(text)
    print("wrote %s (%d proxies)" % (OUTPUT, len(proxies)))
    return 0


if __name__ == "__main__":
    sys.exit(main())

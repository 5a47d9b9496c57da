"""The docs' links: every relative link of README.md and docs/**/*.md names a file of the repository,
and a link out of the repository goes only to a well-known site over http(s).

A link is a Markdown link or image, ``[text](target)`` / ``![alt](target)``, a reference
definition ``[name]: target``, an autolink ``<https://...>`` or an HTML ``href`` / ``src``; links
inside code (fenced blocks, `spans`) are text, not links, and are not followed. Any http(s),
ftp or file address written anywhere in a doc, code included, must be on a well-known site
(:data:`WELL_KNOWN`): a new site is added there on purpose, never by accident.
"""

from __future__ import annotations

import glob
import os
import re
from urllib.parse import unquote, urlparse

import pytest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
DOCS = ["README.md"] + sorted(os.path.relpath(p, ROOT) for p in glob.glob(os.path.join(ROOT, "docs", "**", "*.md"),
                                                                           recursive=True))

WELL_KNOWN = ("doi.org", "github.com", "nvidia.github.io", "arxiv.org", "wikipedia.org", "docs.python.org",
              "openusd.org", "numpy.org", "matplotlib.org", "docs.dask.org", "spheric-sph.org")
"""Sites a doc may link to (a host or any of its subdomains)."""

_FENCE = re.compile(r"^(```|~~~).*?^\1", re.S | re.M)
_SPAN = re.compile(r"`[^`\n]*`")
_INLINE = re.compile(r"!?\[(?:[^\[\]]|\[[^\]]*\])*\]\(\s*<?([^)\s>]+)>?(?:\s+\"[^\"]*\")?\s*\)")
_REFERENCE = re.compile(r"^\s{0,3}\[[^\]]+\]:\s*<?(\S+?)>?(?:\s|$)", re.M)
_AUTOLINK = re.compile(r"<([a-z][a-z0-9+.-]*:[^>\s]+)>", re.I)
_HTML = re.compile(r"\b(?:href|src)\s*=\s*[\"']([^\"']+)[\"']", re.I)
_ADDRESS = re.compile(r"\b(?:https?|ftp|file)://[^\s)>\]`\"']+", re.I)


def links(text: str) -> list[str]:
    """The link targets of a Markdown text, code left out."""
    prose = _SPAN.sub("", _FENCE.sub("", text))
    found = []
    for pattern in (_INLINE, _REFERENCE, _AUTOLINK, _HTML):
        found += pattern.findall(prose)
    return found


def is_well_known(url: str) -> bool:
    host = (urlparse(url).hostname or "").lower()
    return any(host == site or host.endswith("." + site) for site in WELL_KNOWN)


def check_doc(doc: str, text: str, root: str = ROOT) -> list[str]:
    """What is wrong with the links of ``doc`` (its path relative to ``root``), one line each."""
    problems = []
    for target in links(text):
        scheme = urlparse(target).scheme.lower()
        if scheme in ("http", "https"):
            if not is_well_known(target):
                problems.append(f"{doc}: {target}: not a well-known site (tests/unit/test_docs.py WELL_KNOWN)")
            continue
        if scheme or target.startswith("/"):
            problems.append(f"{doc}: {target}: links outside the repository (give a path relative to the doc)")
            continue
        path = unquote(target.split("#", 1)[0].split("?", 1)[0])
        if not path:
            continue  # a heading of the same doc
        full = os.path.normpath(os.path.join(root, os.path.dirname(doc), path))
        if os.path.commonpath([full, root]) != root:
            problems.append(f"{doc}: {target}: leaves the repository")
        elif not os.path.exists(full):
            problems.append(f"{doc}: {target}: no such file in the repository")
    for address in _ADDRESS.findall(text):
        if not (address.lower().startswith(("http://", "https://")) and is_well_known(address)):
            problems.append(f"{doc}: {address}: an address outside the well-known sites")
    return problems


def test_the_docs_are_found():
    assert "README.md" in DOCS and os.path.join("docs", "architecture.md") in DOCS
    assert any(d.startswith(os.path.join("docs", "validation", "")) for d in DOCS)


@pytest.mark.parametrize("doc", DOCS)
def test_every_link_of_a_doc_resolves(doc):
    with open(os.path.join(ROOT, doc), encoding="utf-8") as f:
        text = f.read()
    assert check_doc(doc, text) == []


def test_the_check_finds_bad_links(tmp_path):
    # a doc with one link of each kind the check refuses, and the kinds it accepts
    (tmp_path / "docs").mkdir()
    (tmp_path / "docs" / "there.md").write_text("x")
    text = "\n".join([
        "[ok](there.md#a-heading) [ok](#top) ![ok](./there.md) [ok](https://doi.org/10.1016/x)",
        "`[in code](missing.md)`", "```", "[in a block](missing.md)", "```",
        "[broken](missing.md) [up](../../outside.md) [abs](/etc/passwd) [file](file:///tmp/x)",
        "[site](https://example.com/x)", "[ref]: gone/away.md", '<a href="nope.html">x</a>',
        "see http://example.org/y",
    ])
    problems = check_doc(os.path.join("docs", "a.md"), text, root=str(tmp_path))
    named = [p.split(": ")[1] for p in problems]
    assert named == ["missing.md", "../../outside.md", "/etc/passwd", "file:///tmp/x", "https://example.com/x",
                     "gone/away.md", "nope.html", "file:///tmp/x", "https://example.com/x", "http://example.org/y"]

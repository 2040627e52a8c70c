"""Rewrite a generated block of a Markdown page in place (shared by the report scripts)."""

import os
import sys


def replace_block(doc_path, begin, end, text, root):
    """Put `text` between the `begin` and `end` markers of `doc_path`.

    Returns True when the page had both markers and was rewritten; False otherwise (the
    caller then prints the text instead).
    """
    if not os.path.exists(doc_path):
        return False
    with open(doc_path) as f:
        doc = f.read()
    if begin not in doc or end not in doc:
        return False
    head, rest = doc.split(begin, 1)
    _, tail = rest.split(end, 1)
    with open(doc_path, "w") as f:
        f.write(head + begin + "\n" + text + "\n" + end + tail)
    print(f"updated {os.path.relpath(doc_path, root)}", file=sys.stderr)
    return True

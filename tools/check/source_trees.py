"""Git tree hashes of source folders as they are in the working tree, uncommitted changes included.

What a generated file (a benchmark report, a README picture) was made from is named by the tree
hashes of the folders it depends on, not by a commit: commits are rewritten when work lands, a
tree hash is the same wherever the same files are. Used by tools/bench/benchmark_docs.py and
tools/pictures/make.py.

  checkout_trees(root, folders)   {folder: tree hash} of the working tree now (what a check compares)
  recorded_trees(root, folders)   the same, each hash followed by "-modified" where the folder
                                  differs from HEAD's (uncommitted or untracked files), so that
                                  a record made from such a tree never matches a clean checkout
  dirty(root, folders)            the folders whose working tree differs from HEAD's
"""
import os
import shutil
import subprocess
import sys
import tempfile

MODIFIED = "-modified"


def git(root, *args, env=None):
    return subprocess.run(["git", "-C", root, *args], capture_output=True, text=True, env=env)


def checkout_trees(root, folders, who="source_trees", what="the reports' source trees"):
    """The git tree hash of each folder as it is in the working tree now, uncommitted
    changes included: the index copied, the folders added to the copy, each folder's tree written."""
    top = git(root, "rev-parse", "--show-toplevel")
    if top.returncode != 0:
        sys.exit(f"{who}: not a git checkout: {what} cannot be checked")
    index = git(root, "rev-parse", "--git-path", "index").stdout.strip()
    with tempfile.TemporaryDirectory() as tmp:
        env = dict(os.environ, GIT_INDEX_FILE=os.path.join(tmp, "index"))
        src = index if os.path.isabs(index) else os.path.join(root, index)
        if os.path.exists(src):
            # copy2 keeps the index's mtime: git then re-reads a file changed in the same second
            # as the index was written (a "racily clean" entry) instead of trusting its stat
            # data, which a fresh copy's newer mtime would make it do.
            shutil.copy2(src, env["GIT_INDEX_FILE"])
        else:
            git(root, "read-tree", "HEAD", env=env)
        added = git(root, "add", "-A", "--", *folders, env=env)
        if added.returncode != 0:
            sys.exit(f"{who}: git add failed: {added.stderr.strip()}")
        out = {}
        for d in folders:
            w = git(root, "write-tree", f"--prefix={d}/", env=env)
            if w.returncode != 0:
                sys.exit(f"{who}: git write-tree --prefix={d}/ failed: {w.stderr.strip()}")
            out[d] = w.stdout.strip()
        return out


def head_trees(root, folders):
    """{folder: tree hash at HEAD} (None for a folder HEAD does not have)."""
    out = {}
    for d in folders:
        r = git(root, "rev-parse", "--verify", "--quiet", f"HEAD:{d}")
        out[d] = r.stdout.strip() if r.returncode == 0 else None
    return out


def dirty(root, folders, who="source_trees", here=None, what="the source trees"):
    """The folders whose working tree (tracked and untracked files) differs from HEAD's."""
    here = here or checkout_trees(root, folders, who, what)
    head = head_trees(root, folders)
    return [d for d in folders if here[d] != head[d]]


def recorded_trees(root, folders, who="source_trees", what="the source trees"):
    """What a generated file records as made from: the working tree's hashes, a folder that
    differs from HEAD's marked with MODIFIED (it can never match a clean tree)."""
    here = checkout_trees(root, folders, who, what)
    changed = set(dirty(root, folders, who, here, what))
    return {d: here[d] + (MODIFIED if d in changed else "") for d in folders}

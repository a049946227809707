"""The dependencies, with the generated client taken from this folder's sibling in a checkout
(`clients/python/pomdp-coder-client`), by name otherwise."""

from pathlib import Path

from setuptools import setup

client = Path(__file__).resolve().parent.parent / "pomdp-coder-client"
requirement = (
    f"pomdp-coder-client @ {client.as_uri()}" if (client / "pyproject.toml").is_file() else "pomdp-coder-client"
)
setup(install_requires=[requirement, "gymnasium==1.4.0", "numpy>=1.21"])

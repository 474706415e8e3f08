"""Packages of the wheel: the code under socialmdp/ and controllers/, and models/ as `socialmdp.models`.

Everything else (metadata, dependencies, package data) is in pyproject.toml. The MJCF files stay in the
top-level models/ folder; `package_dir` ships them inside the package, where
`socialmdp.physical.assets` finds them in an installed copy.
"""

from setuptools import find_packages, setup

setup(
    packages=find_packages(include=["socialmdp", "socialmdp.*", "controllers", "controllers.*"])
    + ["socialmdp.models"],
    package_dir={"socialmdp.models": "models"},
)

"""What colcon's ament_python build needs beyond pyproject.toml: the ament index marker and package.xml.

Everything else (metadata, packages, package data, the console scripts) is in
pyproject.toml; setup.cfg puts the scripts where ``ros2 run`` looks for them.
``python_requires`` is here, not in pyproject.toml: colcon reads the setup
arguments back with ``ast.literal_eval``, which fails on the SpecifierSet that
setuptools makes of pyproject's ``requires-python``.
"""

from setuptools import setup

setup(python_requires=">=3.10",
      data_files=[("share/ament_index/resource_index/packages", ["resource/qsdc_ros"]),
                 ("share/qsdc_ros", ["package.xml"])])

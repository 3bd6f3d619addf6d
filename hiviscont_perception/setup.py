from setuptools import find_packages, setup

PACKAGE = "hiviscont_perception"

setup(
    name=PACKAGE,
    version="0.1.0",
    packages=find_packages(exclude=["test"]),
    data_files=[
        ("share/ament_index/resource_index/packages", ["resource/" + PACKAGE]),
        ("share/" + PACKAGE, ["package.xml"]),
    ],
    install_requires=["setuptools"],
    zip_safe=True,
    maintainer="Hi-Viscont maintainers",
    maintainer_email="maintainers@hiviscont.org",
    description="Segments and localises objects on a mono-coloured table from RGB-D camera views.",
    license="Apache-2.0",
    entry_points={"console_scripts": ["perception = hiviscont_perception.perception_node:main"]},
)

from setuptools import find_packages, setup

PACKAGE = "hiviscont_concepts"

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
    description="Concept server: teach, classify, query and list concepts of a FALCON or Hi-Viscont concept memory.",
    license="Apache-2.0",
    entry_points={"console_scripts": ["concept_server = hiviscont_concepts.concept_server_node:main"]},
)

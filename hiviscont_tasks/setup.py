from setuptools import find_packages, setup

PACKAGE = "hiviscont_tasks"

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
    description="Task node: scene graph from a demonstration, goal graph from a request, and the build loop.",
    license="Apache-2.0",
    entry_points={"console_scripts": ["task_node = hiviscont_tasks.task_node:main",
                                    "bag_record = hiviscont_tasks.bag:main",
                                    "live_view = hiviscont_tasks.live_view_node:main"]},
)

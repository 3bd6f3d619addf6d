from setuptools import find_packages, setup

PACKAGE = "hiviscont_robot"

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
    description="Simulated Franka FR3 (MuJoCo, mink differential IK): cameras, joint states, pick-and-place and simulator services.",
    license="Apache-2.0",
    entry_points={"console_scripts": ["sim_robot = hiviscont_robot.sim_robot_node:main"]},
)

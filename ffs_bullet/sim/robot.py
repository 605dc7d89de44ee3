"""The robot's geometry, read from its URDF so the kinematics and the physics share one truth."""

from __future__ import annotations

import math
import xml.etree.ElementTree as ET
from dataclasses import dataclass
from pathlib import Path

from .. import URDF_DIR
from ..errors import InputError

DEFAULT_URDF = URDF_DIR / "diffbot.urdf"


@dataclass(frozen=True)
class RobotSpec:
    """Geometry of a differential-drive URDF robot (m) and the names of its links and joints."""

    urdf: str
    wheel_radius: float
    wheel_separation: float
    body_radius: float
    axle_height: float
    laser_height: float
    antenna_height: float
    left_joint: str = "left_wheel_joint"
    right_joint: str = "right_wheel_joint"
    laser_link: str = "laser_link"
    antenna_link: str = "antenna_link"

    @classmethod
    def from_urdf(cls, path: str | Path = DEFAULT_URDF) -> RobotSpec:
        path = Path(path)
        try:
            root = ET.parse(path).getroot()
        except (OSError, ET.ParseError) as exc:
            raise InputError(f"cannot read robot URDF ({exc})", source=str(path)) from None
        links = {link.get("name"): link for link in root.iter("link")}
        joints = {j.get("name"): j for j in root.iter("joint")}

        def origin(joint: str) -> tuple[float, float, float]:
            if joint not in joints:
                raise InputError(f"expected a joint named '{joint}'", source=str(path), key="joint")
            o = joints[joint].find("origin")
            return tuple(float(v) for v in (o.get("xyz", "0 0 0") if o is not None else "0 0 0").split())

        def radius(link: str) -> float:
            geom = links[link].find("collision/geometry/cylinder")
            if geom is None:
                geom = links[link].find("collision/geometry/sphere")
            if geom is None:
                raise InputError(f"expected a collision cylinder or sphere in link '{link}'", source=str(path),
                                 key="link")
            return float(geom.get("radius"))

        wheel_radius = radius("left_wheel")
        body_radius = radius("base_link")
        left, right = origin("left_wheel_joint"), origin("right_wheel_joint")
        return cls(urdf=str(path), wheel_radius=wheel_radius, wheel_separation=math.dist(left, right),
                   body_radius=body_radius, axle_height=wheel_radius,
                   laser_height=wheel_radius + origin("laser_joint")[2],
                   antenna_height=wheel_radius + origin("antenna_joint")[2])

"""Pick-and-place with grasp verification and retries, independent of ROS.

The skill knows the object only as perceived (centre, yaw and footprint, from a camera) and the
arm only through its joint states. Sequence: check the place footprint is free (depth), approach
above the object, descend on a straight line, close until the fingers stop, verify from the
finger opening (they stopped on something, and still hold it after a short lift), lift, transport,
place at the requested position and yaw, release (ease off, settle, open), retreat, go home. On
a failed grasp the object is re-perceived through the `perceive` hook and the grasp retried, up to
max_attempts. With a `locate_placed` hook the placement is then checked from a camera: an object
seen off its target by more than the tolerance (pushed on release, turned in the fingers, or
picked off-centre from an estimate the pick camera saw obliquely) is picked up where it was seen
and put down again, up to max_place_corrections times. The placed pose reported is where the hand
put the object (forward kinematics of the measured joints); the camera's sighting is reported
beside it. A sighting off the target counts only when a second look agrees (sensor noise).

Failure reasons (for people): unreachable, no_object, grasp_failed, placement_blocked,
perception_failed, dropped (the fingers closed on nothing during transport), invalid, cancelled.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np

from hiviscont.robot.controller import ArmController, MotionError
from hiviscont.robot.ik import pose_matrix
from hiviscont.robot.simulation import GRIPPER_OPEN, Simulation

PAD_HALF_HEIGHT = 0.009  # finger pads reach this far below the TCP
FINGERTIP_CLEARANCE = 0.002  # keep the fingertips this far above the table
MIN_GRASP_OPENING = 0.003  # a finger closing further than this holds nothing (m per finger)
TALL_ASPECT = 1.5  # height over footprint width above which an object counts as tall
HOLD_SLIP_M = 0.002  # the fingers closing this much further during the lift: the object slipped out
FINGER_WIDTH = 0.020  # a finger's extent along the jaw (fr3.xml finger box, 2 x 0.01)
FINGER_THICKNESS = 0.010  # and in the closing direction (2 x 0.005)


class CancelledMotion(RuntimeError):
    """The caller cancelled; raised between motions, never with an object in the hand."""


class DroppedObject(RuntimeError):
    """The fingers closed on nothing while carrying: the object fell on the way."""


class PerceptionUnavailable(RuntimeError):
    """The cameras or the segmenter could not answer (as opposed to: they answered, no object)."""


@dataclass(frozen=True)
class ObjectEstimate:
    """A perceived object: centre (base frame), yaw about the vertical, optional size (l, w, h)."""

    position: tuple[float, float, float]
    yaw: float
    size: tuple[float, float, float] | None = None


@dataclass(frozen=True)
class PickPlaceRequest:
    pick: ObjectEstimate
    place_position: tuple[float, float, float]
    place_yaw: float
    max_attempts: int = 3
    yaw_symmetric: bool = True  # the object looks the same turned by 180 degrees (house blocks)


@dataclass
class PickPlaceResult:
    success: bool
    message: str
    failure_reason: str = ""
    attempts: int = 0
    placed_pose: "ObjectEstimate | None" = None  # from the hand's pose at release (proprioception)
    sim_time_s: float = 0.0
    wall_time_s: float = 0.0
    time_optimal_s: float = 0.0  # the same waypoints at the FR3's limits, rest to rest
    grasp_opening_m: float = 0.0  # per finger, measured after closing
    attempt_log: list[str] = field(default_factory=list)
    placement_seen: "ObjectEstimate | None" = None  # the placed object as the camera saw it last
    place_corrections: int = 0


@dataclass(frozen=True)
class SkillConfig:
    approach_height: float = 0.10  # above the grasp/place TCP height
    lift_check_height: float = 0.03
    transport_height: float = 0.12  # TCP clearance above the table while transporting
    release_drop: float = 0.001  # place the object this far above its target before releasing
    # Release in two steps: ease the fingers this far off the object and let it settle, then open.
    # Opening at once from the squeeze pushes a figurine sideways (1-4 mm on development trials).
    release_ease_m: float = 0.001
    release_settle_s: float = 0.15
    reach_radius: float = 0.80  # distance from the shoulder (0, 0, 0.333) the hand can reach
    clear_view_before_perceive: bool = True  # go home first, so the arm does not hide the object
    # Open each finger only this far beyond the object's side, not fully: fully open (40 mm per
    # finger) the 16 mm fingers of a 30 mm-wide tile land 25-41 mm from its centre line, on a
    # neighbour one inch away; the study inventory and the built structures are that dense.
    pregrasp_clearance: float = 0.007
    grasp_height_fraction: float = 0.25  # grip at most this fraction of the height above the centre
    tall_grasp_height_fraction: float = 0.0  # the same for objects taller than TALL_ASPECT x their width
    # Placement check (with a locate_placed hook): seen further than this from the target, or turned
    # further than place_tolerance_deg (objects with an axis), the object is put down again.
    place_tolerance_m: float = 0.002
    place_tolerance_deg: float = 5.0
    max_place_corrections: int = 2


# Re-perception: the object near the old estimate, None when there is none; raises
# PerceptionUnavailable when it cannot tell.
Perceive = Callable[[ObjectEstimate], "ObjectEstimate | None"]
PhaseHook = Callable[[str, int], None]  # (phase, attempt)
# Occupancy of a footprint (the place, or where a finger goes down): (centre, yaw, size (l, w, h),
# object being picked) -> why something stands in it, or "".
Occupancy = Callable[[tuple[float, float, float], float, tuple[float, float, float], "ObjectEstimate | None"], str]


def wrap_angle(angle: float) -> float:
    return math.atan2(math.sin(angle), math.cos(angle))


SQUARE_TOLERANCE_M = 0.005  # length and width this close: the object can be gripped either way
AXIS_ASPECT = 1.25  # length over width from which a perceived footprint's yaw is trusted


def is_square(size: tuple[float, float, float] | None) -> bool:
    return size is not None and abs(size[0] - size[1]) <= SQUARE_TOLERANCE_M


def placement_offset(seen: ObjectEstimate, target: ObjectEstimate) -> tuple[float, float]:
    """Distance (m) on the table and turn (degrees, modulo the half turn a footprint allows) between a
    placed object as seen and its target; the turn is NaN for footprints without a clear axis."""
    distance = math.dist(seen.position[:2], target.position[:2])
    size = seen.size or target.size
    if size is None or max(size[0], size[1]) < AXIS_ASPECT * min(size[0], size[1]):
        return distance, math.nan
    return distance, math.degrees(abs(wrap_angle(2 * (seen.yaw - target.yaw))) / 2)


def tcp_down_rotation(yaw: float) -> np.ndarray:
    """TCP pointing down with the hand's x axis (the grasped object's length) at yaw."""
    c, s = math.cos(yaw), math.sin(yaw)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]]) @ np.diag([1.0, -1.0, -1.0])


class PickPlaceSkill:
    """Pick-and-place on the simulated arm. `sim` is used as the arm's hardware interface only:
    joint commands and states, finger commands and opening; objects are known through the hooks."""

    def __init__(self, sim: Simulation, controller: ArmController, perceive: Perceive, occupancy: Occupancy,
                 config: SkillConfig | None = None, locate_placed: Perceive | None = None):
        self.sim = sim
        self.controller = controller
        self.perceive = perceive
        self.occupancy = occupancy
        # the object near its target (an estimate at the target pose), from a camera that sees it
        self.locate_placed = locate_placed
        self.config = config or SkillConfig()
        # Hook for tests: called once after the first grasp approach is planned (e.g. to move the
        # object after perception).
        self.before_grasp: Callable[[int], None] | None = None
        self._on_phase: PhaseHook | None = None
        self._should_cancel: Callable[[], bool] | None = None

    # ------------------------------------------------------------------ geometry
    def _grasp_tcp_z(self, estimate: ObjectEstimate) -> float:
        x, y, z = estimate.position
        height = estimate.size[2] if estimate.size else 2 * z
        top = z + height / 2
        bottom = z - height / 2
        # Pads high on the object (grips the arch's solid top, the tiles' full edge), but not above
        # its upper quarter (tall figurines: grip the body, not the head); tips off the table.
        fraction = self.config.grasp_height_fraction
        if estimate.size and height > TALL_ASPECT * min(estimate.size[0], estimate.size[1]):
            # tall and narrow (a horse on thin legs): grip at the middle, so the object neither
            # swings in the hand nor lands tilted when the fingers open
            fraction = self.config.tall_grasp_height_fraction
        high = min(top - PAD_HALF_HEIGHT - 0.001, z + fraction * height)
        return max(high, bottom + PAD_HALF_HEIGHT + FINGERTIP_CLEARANCE)

    def _pregrasp_opening(self, estimate: ObjectEstimate, turned: bool) -> float:
        """Finger opening (per finger) for a grasp across the width, or across the length if turned."""
        if estimate.size is None:
            return GRIPPER_OPEN
        across = estimate.size[0] if turned else estimate.size[1]
        return min(GRIPPER_OPEN, across / 2 + self.config.pregrasp_clearance)

    def _finger_zones_blocked(self, estimate: ObjectEstimate, turned: bool) -> str:
        """Why the table beside the object, where the two open fingers go down to grip across its
        width (or across its length if turned), is not free; "" when both sides are free."""
        across = estimate.size[0] if turned else estimate.size[1]
        reach = self._pregrasp_opening(estimate, turned) - across / 2 + FINGER_THICKNESS
        closing_yaw = estimate.yaw if turned else estimate.yaw + math.pi / 2
        x, y, z = estimate.position
        for side in (1.0, -1.0):
            offset = side * (across / 2 + reach / 2)
            centre = (x + offset * math.cos(closing_yaw), y + offset * math.sin(closing_yaw), z)
            blocked = self.occupancy(centre, closing_yaw, (reach, FINGER_WIDTH, estimate.size[2]), estimate)
            if blocked:
                return blocked
        return ""

    def _grip_turned(self, estimate: ObjectEstimate, attempt: int) -> bool:
        """A square object can be gripped across either pair of sides: first across the pair whose
        finger zones are free (objects set touching in a row leave room only across the row), and
        each retry across the other pair (a neighbour a few millimetres away on one side, so close
        that a finger lands on it, is rarely as close on the other)."""
        if not is_square(estimate.size):
            return False
        retry = attempt % 2 == 0
        # only a blocked first pair with a free other pair swaps the order
        if self._finger_zones_blocked(estimate, False) and not self._finger_zones_blocked(estimate, True):
            return not retry
        return retry

    def _hand_yaw_for(self, object_yaw: float, reference: float = 0.0) -> float:
        """Hand yaw aligned with the object, the 180-degree twin closest to reference."""
        candidates = [wrap_angle(object_yaw), wrap_angle(object_yaw + math.pi)]
        return min(candidates, key=lambda yaw: abs(wrap_angle(yaw - reference)))

    def _reachable(self, poses: list[np.ndarray]) -> str:
        q = self.controller.ik.q
        for pose in poses:
            position = pose[:3, 3]
            if math.dist(position, (0.0, 0.0, 0.333)) > self.config.reach_radius or math.hypot(*position[:2]) < 0.25:
                return f"({position[0]:.3f}, {position[1]:.3f}, {position[2]:.3f}) is outside the arm's reach"
            q, ok = self.controller.ik.solve(pose, q)
            if not ok:
                return f"no IK solution within the FR3 joint limits at ({position[0]:.3f}, {position[1]:.3f}, {position[2]:.3f})"
        return ""

    # ------------------------------------------------------------------ the skill
    def run(self, request: PickPlaceRequest, on_phase: PhaseHook | None = None,
            should_cancel: Callable[[], bool] | None = None) -> PickPlaceResult:
        """on_phase(phase, attempt) is told each phase as it starts; should_cancel() is asked before each
        grasp attempt: a cancel stops there and sends the arm home (an object in the hand is put down first)."""
        self._on_phase, self._should_cancel = on_phase, should_cancel
        wall_start = time.perf_counter()
        sim_start = self.sim.time
        self.controller.sync()
        first_waypoint = len(self.controller.log.waypoints) - 1
        try:
            result = self._run(request)
        except CancelledMotion as cancelled:
            self._go_home_safely()
            result = PickPlaceResult(False, f"cancelled {cancelled}; the arm went home", "cancelled")
        except MotionError as error:
            self._go_home_safely()
            result = PickPlaceResult(False, f"motion failed: {error}", "unreachable")
        except DroppedObject as dropped:
            self._go_home_safely()
            result = PickPlaceResult(False, f"{dropped}; the arm went home", "dropped")
        result.sim_time_s = self.sim.time - sim_start
        result.wall_time_s = time.perf_counter() - wall_start
        result.time_optimal_s = self.controller.log.time_optimal_s(first_waypoint)
        return result

    def _go_home_safely(self) -> None:
        try:
            self._go_home()
        except MotionError:
            pass

    def _run(self, request: PickPlaceRequest) -> PickPlaceResult:
        cfg = self.config
        values = [*request.pick.position, request.pick.yaw, *request.place_position, request.place_yaw]
        if not all(math.isfinite(float(v)) for v in values):
            return PickPlaceResult(False, "pick and place poses must be finite numbers", "invalid")
        size = request.pick.size
        if size is None or len(size) != 3 or not all(math.isfinite(float(v)) and 0.0 < float(v) < 0.5 for v in size):
            return PickPlaceResult(False, "the perceived object's footprint (length, width, height) must be "
                                   "positive and below 0.5 m", "invalid")
        if request.max_attempts < 1:
            return PickPlaceResult(False, "max_attempts must be at least 1", "invalid")
        estimate = request.pick
        attempts = 0
        attempt_log: list[str] = []
        # Check the place first: never pick what cannot be put down.
        self._phase("checking_place", 0)
        failure = self._check_place(request, size, estimate)
        if failure is not None:
            return failure
        while attempts < request.max_attempts:
            if self._should_cancel is not None and self._should_cancel():
                raise CancelledMotion(f"before grasp attempt {attempts + 1}")
            attempts += 1
            outcome, reason, grasp = self._attempt_grasp(estimate, attempts)
            attempt_log.append(f"attempt {attempts}: {outcome}")
            if outcome == "unreachable":
                self._go_home()
                return PickPlaceResult(False, f"pick pose unreachable: {reason}", "unreachable", attempts,
                                       attempt_log=attempt_log)
            if outcome == "ok":
                placed = self._transport_and_place(request, estimate, grasp)
                seen, corrections, note = self._check_placement(request, attempt_log)
                return PickPlaceResult(True, f"placed the object after {attempts} attempt(s){note}", "", attempts,
                                       placed, grasp_opening_m=grasp["measured_opening"], attempt_log=attempt_log,
                                       placement_seen=seen, place_corrections=corrections)
            # Failed grasp: look again where the object was believed to be.
            if cfg.clear_view_before_perceive:
                self._go_home()
            try:
                self._phase("looking_again", attempts)
                new_estimate = self.perceive(estimate)
            except PerceptionUnavailable as error:
                self._go_home()
                return PickPlaceResult(False, f"grasp attempt {attempts} failed ({outcome}) and the object could "
                                       f"not be looked for again: {error}", "perception_failed", attempts,
                                       attempt_log=attempt_log)
            if new_estimate is None:
                self._go_home()
                return PickPlaceResult(False, f"no object found near ({estimate.position[0]:.3f}, "
                                       f"{estimate.position[1]:.3f}) after attempt {attempts}", "no_object",
                                       attempts, attempt_log=attempt_log)
            estimate = ObjectEstimate(new_estimate.position, new_estimate.yaw, new_estimate.size or estimate.size)
        self._go_home()
        return PickPlaceResult(False, f"grasp failed after {attempts} attempts", "grasp_failed", attempts,
                               attempt_log=attempt_log)

    def _check_placement(self, request: PickPlaceRequest, attempt_log: list[str]
                         ) -> tuple[ObjectEstimate | None, int, str]:
        """Look for the object at its target; put it down again while it is off. Returns the last
        sighting, the corrections made and a note for the result's message."""
        if self.locate_placed is None:
            return None, 0, ""
        cfg = self.config
        target = ObjectEstimate(tuple(float(v) for v in request.place_position), float(request.place_yaw),
                                request.pick.size)
        corrections = 0
        while True:
            self._phase("checking_placement", corrections)
            try:
                seen = self._sighting(target)
            except PerceptionUnavailable as error:
                return None, corrections, f"; the placement could not be checked: {error}"
            if seen is None:
                return None, corrections, "; the camera did not find it at its target"
            off_m, off_deg = placement_offset(seen, target)
            note = f"; seen {off_m * 1000:.1f} mm" + (f" and {off_deg:.1f} deg" if math.isfinite(off_deg) else "") + \
                " from its target" + (f" after {corrections} correction(s)" if corrections else "")
            if self._within_tolerance(off_m, off_deg) or corrections >= cfg.max_place_corrections:
                return seen, corrections, note
            corrections += 1
            self._phase("correcting", corrections)
            pick = ObjectEstimate(seen.position, seen.yaw, seen.size or target.size)
            outcome, reason, grasp = self._attempt_grasp(pick, 1)
            attempt_log.append(f"correction {corrections}: {outcome}")
            if outcome != "ok":
                self._go_home()
                if outcome == "unreachable":
                    return seen, corrections, f"{note}; it could not be picked up again: {reason}"
                continue
            self._transport_and_place(request, pick, grasp)

    def _within_tolerance(self, off_m: float, off_deg: float) -> bool:
        return off_m <= self.config.place_tolerance_m and not off_deg > self.config.place_tolerance_deg

    def _seen_within(self, seen: ObjectEstimate, target: ObjectEstimate) -> bool:
        return self._within_tolerance(*placement_offset(seen, target))

    def _sighting(self, target: ObjectEstimate) -> ObjectEstimate | None:
        """The placed object as seen; seen off its target, a second look must agree before it counts
        as off (a noisy camera's single frame can be a few millimetres out), and the two positions
        are averaged. Identical frames (exact sensors) agree by themselves."""
        first = self.locate_placed(target)
        if first is None or self._seen_within(first, target):
            return first
        second = self.locate_placed(target)
        if second is None or self._seen_within(second, target):
            return second if second is not None else first
        middle = tuple((a + b) / 2 for a, b in zip(first.position, second.position))
        return ObjectEstimate(middle, second.yaw, second.size or first.size)

    def _check_place(self, request: PickPlaceRequest, size, estimate: ObjectEstimate) -> PickPlaceResult | None:
        place = (float(request.place_position[0]), float(request.place_position[1]), float(request.place_position[2]))
        if place[2] < size[2] / 2 - 0.003:
            return PickPlaceResult(False, f"place height {place[2]:.3f} m puts the object into the table "
                                   f"(centre must be at least {size[2] / 2:.3f} m)", "invalid")
        grasp_z = self._grasp_tcp_z(estimate)
        tcp_above_centre = grasp_z - estimate.position[2]
        place_tcp = pose_matrix((place[0], place[1], place[2] + tcp_above_centre),
                                tcp_down_rotation(self._hand_yaw_for(request.place_yaw)))
        reason = self._reachable([place_tcp])
        if reason:
            return PickPlaceResult(False, f"place pose unreachable: {reason}", "unreachable")
        blocked = self.occupancy(place, float(request.place_yaw), size, estimate)
        if blocked:
            return PickPlaceResult(False, f"place pose ({place[0]:.3f}, {place[1]:.3f}) is occupied: {blocked}",
                                   "placement_blocked")
        return None

    def _attempt_grasp(self, estimate: ObjectEstimate, attempt: int):
        cfg = self.config
        ctrl = self.controller
        x, y, _ = estimate.position
        grasp_z = self._grasp_tcp_z(estimate)
        turned = self._grip_turned(estimate, attempt)
        preferred = self._hand_yaw_for(estimate.yaw + (math.pi / 2 if turned else 0.0))
        # Either jaw orientation grips a block; try the other one if the first is out of reach.
        reason = ""
        for hand_yaw in (preferred, wrap_angle(preferred + math.pi)):
            rotation = tcp_down_rotation(hand_yaw)
            grasp = pose_matrix((x, y, grasp_z), rotation)
            above = pose_matrix((x, y, grasp_z + cfg.approach_height), rotation)
            reason = self._reachable([above, grasp])
            if not reason:
                break
        if reason:
            return "unreachable", reason, None
        if self.before_grasp is not None:
            self.before_grasp(attempt)
        open_to = self._pregrasp_opening(estimate, turned)
        self._phase("approaching", attempt)
        ctrl.move_to(above, gripper=open_to, converge=False)
        if self._should_cancel is not None and self._should_cancel():
            raise CancelledMotion(f"above the object, before grasp attempt {attempt}")
        self._phase("grasping", attempt)
        ctrl.move_line(grasp, gripper=open_to)
        closed = ctrl.actuate_gripper(0.0)
        if closed < MIN_GRASP_OPENING:
            self._release_and_rise(above, open_to)
            return f"fingers closed on nothing ({closed * 1000:.1f} mm)", "", None
        lift = pose_matrix((x, y, grasp_z + cfg.lift_check_height), rotation)
        self._phase("lifting", attempt)
        ctrl.move_line(lift, gripper=0.0, converge=False)
        held = self.sim.gripper_opening()
        if held < MIN_GRASP_OPENING or closed - held > HOLD_SLIP_M:
            self._release_and_rise(above, open_to)
            return (f"the object slipped from the fingers while lifting (opening {closed * 1000:.1f} -> "
                    f"{held * 1000:.1f} mm)"), "", None
        # The object sits in the hand as planned: grasped at its perceived centre, and the coupled
        # fingers centre it across the jaws.
        return "ok", "", {"hand_yaw": hand_yaw, "object_yaw": estimate.yaw,
                          "tcp_above_centre": grasp_z - estimate.position[2], "rotation": rotation,
                          "opening": open_to, "measured_opening": held}

    def _release_and_rise(self, above: np.ndarray, opening: float) -> None:
        self.controller.actuate_gripper(opening)
        self.controller.move_line(above, gripper=opening, converge=False)

    def _transport_and_place(self, request: PickPlaceRequest, estimate: ObjectEstimate, grasp: dict) -> ObjectEstimate:
        cfg = self.config
        ctrl = self.controller
        # The hand turns by the same angle as the object; for 180-degree-symmetric blocks pick the
        # twin closest to the grasp yaw so the wrist turns as little as possible.
        delta = wrap_angle(grasp["hand_yaw"] - grasp["object_yaw"])
        place_hand_yaw = wrap_angle(request.place_yaw + delta)
        if request.yaw_symmetric:
            place_hand_yaw = self._hand_yaw_for(place_hand_yaw, reference=grasp["hand_yaw"])
        rotation = tcp_down_rotation(place_hand_yaw)
        px, py, pz = (float(v) for v in request.place_position)
        tcp_z = pz + grasp["tcp_above_centre"] + cfg.release_drop
        place = pose_matrix((px, py, tcp_z), rotation)
        carry_z = max(cfg.transport_height, tcp_z + cfg.approach_height)
        self._phase("transporting", 0)
        tcp_now = ctrl.tcp_target_pose()[:3, 3]
        ctrl.move_line(pose_matrix((tcp_now[0], tcp_now[1], carry_z), grasp["rotation"]), gripper=0.0, converge=False)
        ctrl.move_to(pose_matrix((px, py, carry_z), rotation), gripper=0.0, converge=False)
        held = self.sim.gripper_opening()
        if held < MIN_GRASP_OPENING:
            raise DroppedObject(f"the object fell from the fingers on the way to the place (opening "
                                f"{grasp['measured_opening'] * 1000:.1f} -> {held * 1000:.1f} mm)")
        self._phase("placing", 0)
        ctrl.move_line(place, gripper=0.0)
        # Where the hand put the object: the measured joints' forward kinematics, less the grasp offset.
        hand = ctrl.ik.tcp_pose(self.sim.arm_q())
        placed = ObjectEstimate((float(hand[0, 3]), float(hand[1, 3]),
                                 float(hand[2, 3] - grasp["tcp_above_centre"] - cfg.release_drop)),
                                wrap_angle(math.atan2(hand[1, 0], hand[0, 0]) - delta), estimate.size)
        # Release no wider than the grasp opened: the structure's next piece is an inch away.
        self._phase("releasing", 0)
        eased = min(grasp["opening"], self.sim.gripper_opening() + cfg.release_ease_m)
        ctrl.actuate_gripper(eased)
        ctrl.hold(cfg.release_settle_s)
        ctrl.actuate_gripper(grasp["opening"])
        ctrl.move_line(pose_matrix((px, py, carry_z), rotation), gripper=grasp["opening"], converge=False)
        self._go_home()
        return placed

    def _phase(self, phase: str, attempt: int) -> None:
        if self._on_phase is not None:
            self._on_phase(phase, attempt)

    def _go_home(self) -> None:
        self._phase("homing", 0)
        self.controller.move_joints(self.sim.config.home_q, gripper=GRIPPER_OPEN)

"""The PyBullet world: a Franka Panda at a table, skills run by inverse kinematics and motor control.

Physics decides every outcome. A grasp opens the fingers as wide as the grip takes, lowers them at the
grip's grab region off the object's centre (paper Table 9), closes them with the grip's force, and
succeeds only if, after closing, both fingers touch the object from the side
and, after lifting, the object has risen with the hand. Too wide, too heavy, slipping and crushing all
come out of the simulation; nothing here lists which grip suits which object.
"""

from __future__ import annotations

import contextlib
import ctypes
import functools
import math
import os
import sys
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np

from nesyc_cli.envs.tabletop.catalog import Catalog, Grip, Spec


@contextlib.contextmanager
def _quiet_stdout():
    """Keep pybullet's C-level banners ("pybullet build time", "argv[0]=") off stdout, which pipes use."""
    sys.stdout.flush()
    saved = os.dup(1)
    try:
        with open(os.devnull, "w") as devnull:
            os.dup2(devnull.fileno(), 1)
            yield
            ctypes.CDLL(None).fflush(None)  # C stdio buffers would print the banner at exit
    finally:
        os.dup2(saved, 1)
        os.close(saved)


with _quiet_stdout():
    import pybullet
import pybullet_data  # noqa: E402


class BulletClient:
    """pybullet's functions bound to one DIRECT physics client."""

    def __init__(self):
        with _quiet_stdout():
            self.id = pybullet.connect(pybullet.DIRECT)

    def __getattr__(self, name):
        return functools.partial(getattr(pybullet, name), physicsClientId=self.id)

    def disconnect(self) -> None:
        if self.id >= 0:
            pybullet.disconnect(physicsClientId=self.id)
            self.id = -1

    def __del__(self):
        with contextlib.suppress(Exception):
            self.disconnect()


TABLE_Z = 0.625
TIME_STEP = 1.0 / 120.0
SOLVER_ITERATIONS = 200
ARM = list(range(7))
FINGERS = [9, 10]
EE_LINK = 11
HOME = [0.0, -0.35, 0.0, -2.3, 0.0, 1.95, math.pi / 4]
ARM_FORCES = [87.0] * 4 + [12.0] * 3
FINGER_OPEN = 0.04
OPEN_FORCE = 20.0
DESCENT_LEGS = 4
SHAPE_FORCE = 60.0  # the fingers hold a grip's opening as the hand goes down: an edge does not wedge them
HOVER = 0.24
JOINT_SPEED = 1.2  # rad/s
CARRY_SPEED = 0.4  # rad/s across the table with a heavy load, so that it is carried without jerks
HEAVY_LOAD = 1.0  # kg
LIFT = 0.12
FLOOR = 0.01
MIN_GAP = 0.003
OPEN_GAP = 0.07
HAND_SPAN, HAND_DEPTH, HAND_RISE = 0.11, 0.04, 0.03  # the Panda hand around its grasp point
FINGER_SPAN = 0.055
PAD_TORSION = 0.1
REACH = 0.01  # the hand must come this close to its grasp point before the fingers close
TILT = math.radians(30)  # an object leaning further than this has fallen over
BROKEN_RGBA = [0.35, 0.3, 0.3, 1.0]
CAMERA_EYE, CAMERA_TARGET, CAMERA_FOV = [1.15, -0.5, 1.3], [0.35, 0.0, 0.85], 60  # arm and workspace


def _ring(spec: Spec) -> tuple[list, list, list]:
    """Boxes (half extents, centres, yaw turns) that make a Hanoi piece with a hole of `spec.hole`:
    a square frame for a tile, an eight-sided ring for a disc."""
    h, r = spec.tall / 2, spec.hole
    if spec.shape == "box":
        sx, sy = spec.size[0] / 2, spec.size[1] / 2
        halves = [[sx, (sy - r) / 2, h]] * 2 + [[(sx - r) / 2, r, h]] * 2
        frames = [[0, (sy + r) / 2, 0], [0, -(sy + r) / 2, 0], [(sx + r) / 2, 0, 0], [-(sx + r) / 2, 0, 0]]
        return halves, frames, [0.0] * 4
    sides, big = 8, spec.radius
    mid, half_t = (big + r) / 2, big * math.tan(math.pi / sides)
    turns = [2 * math.pi * i / sides for i in range(sides)]
    halves = [[(big - r) / 2, half_t, h]] * sides
    frames = [[mid * math.cos(a), mid * math.sin(a), 0] for a in turns]
    return halves, frames, turns


@dataclass
class Outcome:
    ok: bool
    reason: str = ""
    detail: dict = field(default_factory=dict)


@dataclass
class Placement:
    name: str
    x: float
    y: float
    z: float = TABLE_Z  # height of the bottom face
    yaw: float = 0.0


class Sim:
    """One physics client. `build` lays out a scene; skills return an Outcome; `facts` reads the state."""

    def __init__(self, catalog: Catalog):
        self.catalog = catalog
        self.client = BulletClient()
        self.steps = 0
        self.bodies: dict[str, int] = {}
        self.names: dict[int, str] = {}
        self.speed = JOINT_SPEED
        self.watcher: Callable[[], None] | None = None  # called every `watch_every` sim steps (frames)
        self.watch_every = 30

    def close(self) -> None:
        self.client.disconnect()

    # ------------------------------------------------------------ scene

    def build(self, placements: list[Placement]) -> None:
        c = self.client
        c.resetSimulation()
        c.setAdditionalSearchPath(pybullet_data.getDataPath())
        c.setTimeStep(TIME_STEP)
        c.setGravity(0, 0, -9.81)
        c.setPhysicsEngineParameter(numSolverIterations=SOLVER_ITERATIONS, deterministicOverlappingPairs=1)
        self.table = c.loadURDF("table/table.urdf", [0.5, 0, 0], useFixedBase=True)
        self.robot = c.loadURDF("franka_panda/panda.urdf", [0, 0, TABLE_Z], useFixedBase=True)
        self.bodies, self.names = {}, {}
        self.grip_scale = 1.0  # the actuator's strength: a weaker gripper closes with less force
        self.grip_scales: dict[str, float] = {}  # one grip's own actuator grown weaker
        self.broken: set[str] = set()
        self.above: str | None = None
        self.yaw = 0.0
        self.steps = 0
        for joint, angle in enumerate(HOME):
            c.resetJointState(self.robot, joint, angle)
        for finger in FINGERS:
            c.resetJointState(self.robot, finger, FINGER_OPEN)
        for finger in FINGERS:  # soft pads: they resist an object turning between them
            c.changeDynamics(self.robot, finger, lateralFriction=1.0, spinningFriction=PAD_TORSION)
        gear = c.createConstraint(
            self.robot,
            FINGERS[0],
            self.robot,
            FINGERS[1],
            pybullet.JOINT_GEAR,
            [1, 0, 0],
            [0, 0, 0],
            [0, 0, 0],
        )
        c.changeConstraint(gear, gearRatio=-1, erp=0.1, maxForce=50)
        self._hold_arm(HOME)
        self._set_fingers(FINGER_OPEN, OPEN_FORCE)
        for placement in placements:
            self._add(self.catalog.spec(placement.name), placement)
        self._settle(40)

    def _add(self, spec: Spec, at: Placement) -> None:
        c = self.client
        rgba = [*spec.color, 1.0]
        orn = c.getQuaternionFromEuler([0, 0, at.yaw])
        if spec.kind in ("tray", "bin"):
            body = self._receptacle(spec, rgba, [at.x, at.y, at.z], orn)
        elif spec.kind == "peg":
            body = self._peg(spec, rgba, [at.x, at.y, at.z], orn)
        else:
            body = self._movable(spec, rgba, [at.x, at.y, at.z + spec.tall / 2], orn)
        self.bodies[spec.name] = body
        self.names[body] = spec.name

    def _movable(self, spec: Spec, rgba: list[float], pos: list[float], orn) -> int:
        c = self.client
        if spec.piece:
            halves, frames, turns = _ring(spec)
            quats = [c.getQuaternionFromEuler([0, 0, a]) for a in turns]
            col = c.createCollisionShapeArray(
                [pybullet.GEOM_BOX] * len(halves),
                halfExtents=halves,
                collisionFramePositions=frames,
                collisionFrameOrientations=quats,
            )
            vis = c.createVisualShapeArray(
                [pybullet.GEOM_BOX] * len(halves),
                halfExtents=halves,
                visualFramePositions=frames,
                visualFrameOrientations=quats,
                rgbaColors=[rgba] * len(halves),
            )
        elif spec.shape == "cylinder":
            col = c.createCollisionShape(pybullet.GEOM_CYLINDER, radius=spec.radius, height=spec.height)
            vis = c.createVisualShape(
                pybullet.GEOM_CYLINDER, radius=spec.radius, length=spec.height, rgbaColor=rgba
            )
        else:
            half = [s / 2 for s in spec.size]
            col = c.createCollisionShape(pybullet.GEOM_BOX, halfExtents=half)
            vis = c.createVisualShape(pybullet.GEOM_BOX, halfExtents=half, rgbaColor=rgba)
        body = c.createMultiBody(spec.mass, col, vis, pos, orn)
        c.changeDynamics(
            body, -1, lateralFriction=spec.friction, spinningFriction=0.001, rollingFriction=0.0001
        )
        return body

    def _peg(self, spec: Spec, rgba: list[float], pos: list[float], orn) -> int:
        """A base plate and a rod, both solid: pieces slide down the rod through their holes."""
        c = self.client
        shapes = [pybullet.GEOM_CYLINDER] * 2
        radii, lengths = [spec.radius, spec.rod], [spec.height, spec.rod_height]
        frames = [[0, 0, spec.height / 2], [0, 0, spec.height + spec.rod_height / 2]]
        col = c.createCollisionShapeArray(
            shapes, radii=radii, lengths=lengths, collisionFramePositions=frames
        )
        vis = c.createVisualShapeArray(
            shapes, radii=radii, lengths=lengths, visualFramePositions=frames, rgbaColors=[rgba] * 2
        )
        return c.createMultiBody(0, col, vis, pos, orn)

    def _receptacle(self, spec: Spec, rgba: list[float], pos: list[float], orn) -> int:
        sx, sy, wall = spec.size[0] / 2, spec.size[1] / 2, spec.wall
        t = 0.005
        halves = [
            [sx, sy, FLOOR / 2],
            [t, sy, wall / 2],
            [t, sy, wall / 2],
            [sx, t, wall / 2],
            [sx, t, wall / 2],
        ]
        frames = [
            [0, 0, FLOOR / 2],
            [sx - t, 0, wall / 2],
            [t - sx, 0, wall / 2],
            [0, sy - t, wall / 2],
            [0, t - sy, wall / 2],
        ]
        c = self.client
        col = c.createCollisionShapeArray(
            [pybullet.GEOM_BOX] * 5, halfExtents=halves, collisionFramePositions=frames
        )
        vis = c.createVisualShapeArray(
            [pybullet.GEOM_BOX] * 5, halfExtents=halves, visualFramePositions=frames, rgbaColors=[rgba] * 5
        )
        return c.createMultiBody(0, col, vis, pos, orn)

    # ------------------------------------------------------------ low-level control

    def _step(self, n: int = 1) -> None:
        for _ in range(n):
            self.client.stepSimulation()
            self.steps += 1
            if self.watcher is not None and self.steps % self.watch_every == 0:
                self.watcher()

    def _settle(self, cap: int = 60) -> None:
        """Step until nothing movable moves, at most `cap` steps."""
        movable = [b for n, b in self.bodies.items() if self.catalog.spec(n).movable]
        for _ in range(cap // 5):
            self._step(5)
            speeds = [np.linalg.norm(self.client.getBaseVelocity(b)[0]) for b in movable]
            if max(speeds, default=0.0) < 0.005:
                return

    def _arm_q(self) -> list[float]:
        return [s[0] for s in self.client.getJointStates(self.robot, ARM)]

    def _hold_arm(self, q) -> None:
        for joint, angle, force in zip(ARM, q, ARM_FORCES, strict=True):
            self.client.setJointMotorControl2(
                self.robot,
                joint,
                pybullet.POSITION_CONTROL,
                targetPosition=float(angle),
                force=force,
                positionGain=0.12,
                maxVelocity=self.speed,
            )

    def _drive(self, q, cap: int = 120, tol: float = 2e-3, watch=None) -> bool:
        """Drive the arm to joint angles `q`; False when it stalls, runs out of steps or `watch` says
        stop (returns True)."""
        self._hold_arm(q)
        prev, still = None, 0
        for _ in range(cap):
            self._step()
            if watch is not None and watch():
                self._hold_arm(self._arm_q())
                return False
            cur = np.array(self._arm_q())
            if np.max(np.abs(cur - q)) < tol:
                return True
            still = still + 1 if prev is not None and np.max(np.abs(cur - prev)) < 2e-5 else 0
            if still >= 8:
                return False
            prev = cur
        return False

    def _ik(self, pos, yaw: float) -> np.ndarray:
        c = self.client
        orn = c.getQuaternionFromEuler([math.pi, 0, yaw])
        lower = [-2.9, -1.76, -2.9, -3.07, -2.9, -0.017, -2.9, 0, 0]
        upper = [2.9, 1.76, 2.9, -0.07, 2.9, 3.75, 2.9, 0.04, 0.04]
        ranges = [u - lo for u, lo in zip(upper, lower, strict=True)]
        rest = HOME[:6] + [HOME[6] - yaw, FINGER_OPEN, FINGER_OPEN]
        q = c.calculateInverseKinematics(
            self.robot,
            EE_LINK,
            list(pos),
            orn,
            lowerLimits=lower,
            upperLimits=upper,
            jointRanges=ranges,
            restPoses=rest,
            maxNumIterations=100,
            residualThreshold=1e-5,
        )
        return np.array(q[:7])

    def _go(self, pos, cap: int = 120, tol: float = 2e-3, watch=None) -> bool:
        return self._drive(self._ik(pos, self.yaw), cap, tol, watch)

    def ee(self) -> np.ndarray:
        return np.array(self.client.getLinkState(self.robot, EE_LINK, computeForwardKinematics=True)[4])

    def _travel(self, x: float, y: float, z: float | None = None) -> bool:
        """Rise to the hover height, cross over, and descend to `z` (None: stay at hover)."""
        hover = TABLE_Z + HOVER
        here = self.ee()
        if here[2] < hover - 0.03:
            self._go([here[0], here[1], hover], tol=1e-2)
        here = self.ee()
        dist = math.hypot(x - here[0], y - here[1])
        legs = max(1, math.ceil(dist / 0.2))
        for i in range(1, legs + 1):
            f = i / legs
            self._go(
                [here[0] + f * (x - here[0]), here[1] + f * (y - here[1]), hover],
                tol=2e-3 if i == legs else 2e-2,
            )
        if z is None:
            return math.dist(self.ee(), [x, y, hover]) < 0.02
        self._go([x, y, z])
        return math.dist(self.ee(), [x, y, z]) < 0.02

    def _set_fingers(self, target: float, force: float, speed: float = 0.3) -> None:
        for finger in FINGERS:
            self.client.setJointMotorControl2(
                self.robot,
                finger,
                pybullet.POSITION_CONTROL,
                targetPosition=target,
                force=force,
                maxVelocity=speed,
            )

    def gap(self) -> float:
        return sum(s[0] for s in self.client.getJointStates(self.robot, FINGERS))

    def _finger_forces(self, body: int) -> list[float]:
        return [
            sum(p[9] for p in self.client.getContactPoints(self.robot, body, finger)) for finger in FINGERS
        ]

    def _side_contact(self, body: int) -> bool:
        """Both fingers press on the body from the side (contact normals mostly horizontal)."""
        for finger in FINGERS:
            points = self.client.getContactPoints(self.robot, body, finger)
            if not any(abs(p[7][2]) < 0.5 and p[9] > 0 for p in points):
                return False
        return True

    def _span(self, name: str, yaw: float) -> float:
        """How far the object reaches along the fingers' closing direction, from its shape and its pose
        now (a box turned 45 degrees is wider than its face; a cup on its side is as wide as it is tall)."""
        spec = self.catalog.spec(name)
        orn = self.client.getBasePositionAndOrientation(self.bodies[name])[1]
        axes = np.array(self.client.getMatrixFromQuaternion(orn)).reshape(3, 3).T  # rows: body axes
        across = np.array([-math.sin(yaw), math.cos(yaw), 0.0])
        along = np.abs(axes @ across)
        if spec.shape == "cylinder":
            return float(2 * spec.radius * math.sqrt(max(0.0, 1 - along[2] ** 2)) + spec.height * along[2])
        return float(along @ np.array(spec.size))

    def _top_contact(self, body: int) -> bool:
        """A finger rests on the body from above: it was too wide to get between the fingers."""
        return any(
            abs(p[7][2]) > 0.5 and p[9] > 0
            for finger in FINGERS
            for p in self.client.getContactPoints(self.robot, body, finger)
        )

    def touches_both(self, body: int) -> bool:
        return all(self.client.getContactPoints(self.robot, body, f) for f in FINGERS)

    # ------------------------------------------------------------ skills

    def grasp(self, name: str, grip: Grip) -> Outcome:
        spec, body = self.catalog.spec(name), self.bodies[name]
        held = self.holding()
        if held:  # the fingers are closed on something already
            return Outcome(False, "hand_full", {"holding": held})
        above = self.resting_on(name)
        if above:
            return Outcome(False, "covered", {"under": above[0]})
        low, high = self.client.getAABB(body)
        centre, orn = self.client.getBasePositionAndOrientation(body)
        gz = max((low[2] + high[2]) / 2, low[2] + 0.008, high[2] - 0.035)
        face = self.yaw + self._face_turn(spec, orn)
        yaw = next(
            (
                y
                for y in (face, face + math.pi / 2, face - math.pi / 2)
                if self._hand_fits(name, centre, y, gz)
            ),
            face,
        )
        offset = grip.offset * spec.width
        gx, gy = centre[0] + offset * math.cos(yaw), centre[1] + offset * math.sin(yaw)
        self.above = None
        self._set_fingers(grip.opening / 2, SHAPE_FORCE)
        self._travel(gx, gy, gz + 0.1)
        touched = functools.partial(self._top_contact, body)
        base = self.yaw
        turns = max(1, math.ceil(abs(yaw - base) / (math.pi / 6)))
        for i in range(1, turns + 1):  # turn the wrist above the object first, then go straight down
            self.yaw = base + (yaw - base) * i / turns
            self._go([gx, gy, gz + 0.1], cap=90, tol=3e-3 if i == turns else 2e-2)
        for i in range(1, DESCENT_LEGS + 1):  # short legs keep the fingers on a vertical line
            z = gz + 0.1 * (1 - i / DESCENT_LEGS)
            self._go([gx, gy, z], cap=90, tol=2e-3 if i == DESCENT_LEGS else 5e-3, watch=touched)
            if self._top_contact(body):  # a finger landed on the object: stop there, as a hand would
                break
        self.yaw = base
        here = self.ee()
        short = math.dist(here, [gx, gy, gz])
        if short > REACH:  # measured before the fingers close, not guessed from the catalogue
            wide = self._top_contact(body) and self._span(name, yaw) > self.gap()
            return self._release(
                Outcome(False, "too_wide" if wide else "stalled", {"short_by": round(short, 4)})
            )
        peak = [0.0]

        def watch() -> bool:
            peak[0] = max(peak[0], *self._finger_forces(body))
            return False

        span = self._span(name, yaw)
        force = grip.force * self.grip_scale * self.grip_scales.get(grip.name, 1.0)
        self._set_fingers(0.0, force)
        for _ in range(40):
            self._step()
            watch()
        on_top = self._top_contact(body)
        gripped = self.gap() > MIN_GAP and self._side_contact(body)
        z0 = self.client.getBasePositionAndOrientation(body)[0][2]
        here = self.ee()
        self._go([here[0], here[1], here[2] + LIFT], cap=90, tol=5e-3, watch=watch)
        self._step(10)
        rose = self.client.getBasePositionAndOrientation(body)[0][2] - z0
        detail = {
            "grip": grip.name,
            "force": round(force, 2),
            "gap": round(self.gap(), 4),
            "peak_force": round(peak[0], 1),
            "rose": round(rose, 3),
        }
        strength = 0.0 if name in self.broken else spec.break_force  # a crushed cup has none left
        if strength is not None and peak[0] > strength:
            self.broken.add(name)
            self.client.changeVisualShape(body, -1, rgbaColor=BROKEN_RGBA)
            return self._release(Outcome(False, "breaks", detail))
        if spec.spring_force is not None and peak[0] > spec.spring_force:
            return self._release(Outcome(False, "springs_out", detail))
        if not gripped:
            wide = on_top and span > grip.opening
            return self._release(Outcome(False, "too_wide" if wide else "closes_on_nothing", detail))
        if rose < 0.6 * LIFT or not self.touches_both(body):
            return self._release(Outcome(False, "slips", detail))
        return Outcome(True, "", detail)

    def _hand_fits(self, name: str, centre, yaw: float, gz: float) -> bool:
        """The hand, turned to `yaw` with its grasp point at `gz`, clears every other thing: its palm
        is 2·HAND_SPAN long across the fingers and starts HAND_RISE above the grasp point, and the open
        fingers reach FINGER_SPAN either side down to the grasp point."""
        across = (-math.sin(yaw), math.cos(yaw))
        zones = [(HAND_SPAN, gz + HAND_RISE, HAND_DEPTH), (FINGER_SPAN, gz - 0.015, 0.015)]
        for other, body in self.bodies.items():
            if other == name:
                continue
            low, high = self.client.getAABB(body)
            for span, above, margin in zones:
                if high[2] < above:
                    continue
                for t in np.linspace(-span, span, 9):
                    x, y = centre[0] + t * across[0], centre[1] + t * across[1]
                    if low[0] - margin < x < high[0] + margin and low[1] - margin < y < high[1] + margin:
                        return False
        return True

    def _face_turn(self, spec: Spec, orn) -> float:
        """The small wrist turn that sets the fingers square to a box's faces."""
        if spec.shape != "box":
            return 0.0
        yaw = self.client.getEulerFromQuaternion(orn)[2]
        return (yaw - self.yaw + math.pi / 4) % (math.pi / 2) - math.pi / 4

    def _release(self, outcome: Outcome) -> Outcome:
        """Open the fingers and take the hand up clear, so that nothing is left leaning on it."""
        self._set_fingers(FINGER_OPEN, OPEN_FORCE)
        self._step(25)
        here = self.ee()
        self._go([here[0], here[1], max(here[2], TABLE_Z + HOVER / 2)], cap=60, tol=1e-2)
        self._settle()
        return outcome

    def open_gripper(self) -> Outcome:
        self._set_fingers(FINGER_OPEN, OPEN_FORCE)
        self._step(25)
        self._settle(90)
        return Outcome(True)

    def back_to_default_pose(self) -> Outcome:
        self.yaw, self.above = 0.0, None
        here = self.ee()
        if here[2] < TABLE_Z + HOVER - 0.03:
            self._go([here[0], here[1], TABLE_Z + HOVER], tol=1e-2)
        self._drive(np.array(HOME), cap=240)
        self._settle(30)
        return Outcome(self.at_home())

    def rotate(self, degrees: float) -> Outcome:
        """Turn the wrist by `degrees` (positive: counter-clockwise seen from above)."""
        here, start = self.ee(), self.yaw
        turns = max(1, math.ceil(abs(degrees) / 30))
        for i in range(1, turns + 1):
            self.yaw = start + math.radians(degrees) * i / turns
            self._go(here, cap=90, tol=2e-3 if i == turns else 2e-2)
        orn = self.client.getLinkState(self.robot, EE_LINK, computeForwardKinematics=True)[5]
        reached = self.client.getEulerFromQuaternion(orn)[2]
        error = abs((reached - self.yaw + math.pi) % (2 * math.pi) - math.pi)
        self._settle(30)
        if error > math.radians(5):
            self.yaw = reached
            return Outcome(False, "joint_limit", {"yaw": round(math.degrees(reached), 1)})
        return Outcome(True, "", {"yaw": round(math.degrees(self.yaw), 1)})

    def _carry_speed(self) -> float:
        held = self.holding()
        load = self.client.getDynamicsInfo(self.bodies[held], -1)[0] if held else 0.0  # a wrist sensor
        return CARRY_SPEED if load > HEAVY_LOAD else JOINT_SPEED

    def move_to(self, target: str) -> Outcome:
        if self.holding() == target:  # the gripper cannot hover above what it holds
            return Outcome(False, "in_hand")
        x, y = self.position(target)[:2]
        self.speed = self._carry_speed()
        try:
            ok = self._travel(x, y)
        finally:
            self.speed = JOINT_SPEED
        self._settle(30)
        self.above = target if ok else None
        return Outcome(ok, "" if ok else "unreachable")

    def place(self, name: str, target: str, spot: tuple[float, float]) -> Outcome:
        """Carry the held object over `spot`, lower it onto whatever lies there, and let go. The last
        stretch goes down in short legs, so that a piece's hole stays on a peg's rod."""
        stack = target in self.bodies and not self.catalog.spec(target).receptacle
        on_target = [o for o in self.resting_on(target) if o != name] if stack else []
        if on_target:  # it would land on what lies there, not on the target
            return Outcome(False, "target_covered", {"under": on_target[0]})
        body = self.bodies[name]
        low = self.client.getAABB(body)[0]
        hold = self.ee()[2] - low[2]
        spec = self.catalog.spec(name)
        surface = self.surface(spot, spec.footprint * 0.8, exclude=name)
        self.above, self.speed = None, self._carry_speed()
        try:
            self._travel(spot[0], spot[1])
        finally:
            self.speed = JOINT_SPEED
        if not self.touches_both(body):
            self._set_fingers(FINGER_OPEN, OPEN_FORCE)
            self._settle(90)
            return Outcome(False, "dropped")
        shift = self.position(name)[:2] - self.ee()[:2]
        x, y = spot[0] - shift[0], spot[1] - shift[1]
        self._go([x, y, TABLE_Z + HOVER], cap=60)
        start, end = TABLE_Z + HOVER, surface + 0.012 + hold
        legs = max(1, math.ceil((start - end) / 0.04))
        for i in range(1, legs + 1):
            self._go([x, y, start + (end - start) * i / legs], cap=60, tol=2e-3 if i == legs else 5e-3)
        self._set_fingers(FINGER_OPEN, OPEN_FORCE)
        self._step(25)
        here = self.ee()
        self._go([here[0], here[1], here[2] + 0.1], cap=60, tol=1e-2)
        self._settle(90)
        return Outcome(True)

    def surface(self, xy, radius: float, exclude: str) -> float:
        """Height of the highest top face under a disc of `radius` around `xy`."""
        z = TABLE_Z
        for other, body in self.bodies.items():
            if other == exclude:
                continue
            low, high = self.client.getAABB(body)
            if low[0] - radius < xy[0] < high[0] + radius and low[1] - radius < xy[1] < high[1] + radius:
                spec = self.catalog.spec(other)
                top = high[2]
                if spec.receptacle:
                    top = low[2] + FLOOR
                elif spec.kind == "peg":
                    top = low[2] + spec.height  # the plate: a piece goes down the rod
                z = max(z, top)
        return z

    def displace(self, name: str, x: float, y: float, yaw: float) -> None:
        """An exogenous move: someone picks the object up and sets it down at (x, y)."""
        body, spec = self.bodies[name], self.catalog.spec(name)
        orn = self.client.getQuaternionFromEuler([0, 0, yaw])
        self.client.resetBasePositionAndOrientation(body, [x, y, TABLE_Z + spec.tall / 2 + 0.002], orn)
        self.client.resetBaseVelocity(body, [0, 0, 0], [0, 0, 0])
        self._settle(60)

    # ------------------------------------------------------------ trying things out

    def save(self) -> tuple:
        """Everything `restore` needs to undo what happens next (to try a plan out)."""
        fields = (set(self.broken), self.above, self.yaw, self.steps, self.grip_scale, dict(self.grip_scales))
        return self.client.saveState(), fields

    def restore(self, saved: tuple) -> None:
        state, (broken, self.above, self.yaw, self.steps, self.grip_scale, scales) = saved
        self.grip_scales = dict(scales)
        self.client.restoreState(stateId=state)
        self.client.removeState(state)
        for name in self.broken - broken:
            rgba = [*self.catalog.spec(name).color, 1.0]
            self.client.changeVisualShape(self.bodies[name], -1, rgbaColor=rgba)
        self.broken = broken
        self._hold_arm(self._arm_q())  # the motors still aim where the trial left them
        self._set_fingers(FINGER_OPEN, OPEN_FORCE)

    def set_dynamics(self, name: str, mass: float | None = None, friction: float | None = None) -> None:
        changes = {k: v for k, v in (("mass", mass), ("lateralFriction", friction)) if v is not None}
        self.client.changeDynamics(self.bodies[name], -1, **changes)

    def dynamics(self, name: str) -> tuple[float, float]:
        """(mass, friction) of an object now."""
        got = self.client.getDynamicsInfo(self.bodies[name], -1)
        return float(got[0]), float(got[1])

    # ------------------------------------------------------------ state

    def position(self, name: str) -> np.ndarray:
        return np.array(self.client.getBasePositionAndOrientation(self.bodies[name])[0])

    def tilt(self, name: str) -> float:
        """The angle between the object's up axis and the vertical."""
        orn = self.client.getBasePositionAndOrientation(self.bodies[name])[1]
        up = self.client.getMatrixFromQuaternion(orn)[8]
        return math.acos(max(-1.0, min(1.0, up)))

    def top(self, name: str) -> float:
        return self.client.getAABB(self.bodies[name])[1][2]

    def resting_on(self, name: str) -> list[str]:
        """The movable objects whose weight rests on `name`."""
        return [
            other
            for other in self.bodies
            if other != name and self.catalog.spec(other).movable and self.support(other) == name
        ]

    def holding(self) -> str | None:
        """The object both fingers press from the side (one resting on the fingertips is not held)."""
        for name, body in self.bodies.items():
            if self.catalog.spec(name).movable and self._side_contact(body):
                return name
        return None

    def at_home(self) -> bool:
        return float(np.max(np.abs(np.array(self._arm_q()) - HOME))) < 0.05

    def turned(self) -> bool:
        folded = abs(math.degrees(self.yaw)) % 180
        return 45 < folded < 135

    def support(self, name: str) -> str | None:
        """What the object rests on: the body below it that carries the largest share of its weight."""
        loads: dict[int, float] = {}
        for point in self.client.getContactPoints(bodyA=self.bodies[name]):
            other = point[2]
            if other == self.robot or point[7][2] < 0.5:
                continue
            loads[other] = loads.get(other, 0.0) + point[9]
        if not loads:
            return None
        best = max(sorted(loads), key=lambda b: loads[b])
        return "table" if best == self.table else self.names.get(best)

    def inside(self, name: str, receptacle: str) -> bool:
        low, high = self.client.getAABB(self.bodies[receptacle])
        x, y, z = self.position(name)
        return low[0] < x < high[0] and low[1] < y < high[1] and low[2] < z < high[2] + 0.05

    def facts(self) -> set[str]:
        specs = {n: self.catalog.spec(n) for n in self.bodies}
        held = self.holding()
        facts: set[str] = set()
        covered: set[str] = set()
        for name, spec in specs.items():
            if not spec.movable:
                continue
            if name == held:
                facts.add(f"holding({name})")
                continue
            for receptacle in (n for n, s in specs.items() if s.receptacle):
                if self.inside(name, receptacle):
                    facts.add(f"in({name},{receptacle})")
            below = self.support(name)
            if below is not None and not (below in specs and specs[below].receptacle):
                covered.add(below)  # a fallen object still lies on what is below it
            if self.tilt(name) > TILT:
                facts.add(f"tilted({name})")
            elif below in covered:
                facts.add(f"on({name},{below})")
        for name, spec in specs.items():
            if (spec.movable or spec.kind == "peg") and name not in covered:
                facts.add(f"clear({name})")
        facts |= {f"broken({n})" for n in self.broken}
        if held is None and self.gap() > OPEN_GAP:
            facts.add("gripper_open")
        if self.above is not None and self.above != held and self._over(self.above):
            facts.add(f"gripper_above({self.above})")
        if self.at_home():
            facts.add("at_home")
        if self.turned():
            facts.add("gripper_turned")
        return facts

    def _over(self, name: str) -> bool:
        low, high = self.client.getAABB(self.bodies[name])
        x, y, z = self.ee()
        return low[0] - 0.01 < x < high[0] + 0.01 and low[1] - 0.01 < y < high[1] + 0.01 and z > high[2]

    # ------------------------------------------------------------ pictures

    def render(self, width: int = 640, height: int = 480) -> np.ndarray:
        view, proj = self._camera(width, height)
        _, _, rgba, _, _ = self.client.getCameraImage(
            width, height, view, proj, renderer=pybullet.ER_TINY_RENDERER
        )
        return np.asarray(rgba, dtype=np.uint8).reshape(height, width, 4)[:, :, :3].copy()

    def _camera(self, width: int, height: int):
        view = self.client.computeViewMatrix(
            cameraEyePosition=CAMERA_EYE, cameraTargetPosition=CAMERA_TARGET, cameraUpVector=[0, 0, 1]
        )
        proj = self.client.computeProjectionMatrixFOV(
            fov=CAMERA_FOV, aspect=width / height, nearVal=0.05, farVal=4.0
        )
        return view, proj

    def labels(self, width: int = 640, height: int = 480) -> list[tuple[str, float, float]]:
        """Each object's name and the pixel (column, row) of its top centre in `render`'s picture."""
        view, proj = self._camera(width, height)
        matrix = np.array(proj).reshape(4, 4).T @ np.array(view).reshape(4, 4).T
        out = []
        for name, body in self.bodies.items():
            x, y, _ = self.position(name)
            clip = matrix @ np.array([x, y, self.client.getAABB(body)[1][2], 1.0])
            u, v = clip[0] / clip[3], clip[1] / clip[3]
            out.append((name, (u + 1) / 2 * width, (1 - v) / 2 * height))
        return out

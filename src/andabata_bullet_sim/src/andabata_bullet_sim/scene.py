"""The static world in a pybullet client (no ROS): terrain tiles, objects, porous volumes.

Each object class of the world file has one builder in BUILDERS; a builder makes the class's
bodies, or the volumes and areas the lidar model sees instead (grass, canopies, puddles,
ditches). Scene also keeps the upper bounds of what rays can hit, for raycaster.sky_beams().
"""
import math

import numpy as np
import pybullet as pb
from andabata_msgs.msg import ObjectClass

from andabata_bullet_sim.raycaster import GRASS, RAY_GROUP, ROBOT, SOLID, TOP_MARGIN
from andabata_bullet_sim.world import build_terrain, walker_position


class Scene:
    """The world's bodies in pybullet client cid, with what each body is (body_info)."""

    def __init__(self, cid, world, sim_cfg):
        self.cid = cid
        self.world = world
        ph = sim_cfg['physics']
        self.friction = ph['friction']
        # No cliff into the void at the world's edge: the stack would see open ground there.
        self.terrain = build_terrain(world).padded(ph['terrain_skirt'])
        self.body_info = {}  # body uid -> (ObjectClass, name)
        self.terrain_uids = set()
        self.grass_bodies = set()
        # porous volumes for the lidar: vertical cylinders (x, y, r, z_lo, z_hi, density,
        # class, height) and spheres (x, y, z, r, density, class)
        self.cylinders = []
        self.spheres = []
        self.puddles = []
        self.ditches = []
        self.walkers = []    # (body uid, object): moved along their polylines by move_walkers()
        self.walker_tops = {}  # walker uid -> its row of object_tops (from _build_tops())
        self._build_terrain_body(ph['terrain_tile'])
        for o in world.objects:
            BUILDERS[o['class']](self, o)
        self._build_arrays()
        self.move_walkers(0.0)
        self._build_tops()

    def static(self, shape, pos, quat=(0, 0, 0, 1), group=SOLID):
        """A body of mass 0 that rays see (group SOLID) or only the robot touches (GRASS)."""
        uid = pb.createMultiBody(0, shape, basePosition=pos, baseOrientation=quat,
                                 physicsClientId=self.cid)
        mask = (RAY_GROUP | ROBOT) if group == SOLID else ROBOT
        pb.setCollisionFilterGroupMask(uid, -1, group, mask, physicsClientId=self.cid)
        pb.changeDynamics(uid, -1, lateralFriction=self.friction, physicsClientId=self.cid)
        return uid

    def add(self, shape, pos, object_class, name, quat=(0, 0, 0, 1), group=SOLID):
        uid = self.static(shape, pos, quat, group)
        self.body_info[uid] = (object_class, name)
        return uid

    def ground_min(self, x, y, radius):
        """The lowest terrain height under a disc (its centre and 8 points of its rim)."""
        a = np.linspace(0, 2 * math.pi, 9)[:-1]
        xs = np.concatenate([[x], x + radius * np.cos(a)])
        ys = np.concatenate([[y], y + radius * np.sin(a)])
        return float(np.min(self.terrain.height_at(xs, ys)))

    def _build_terrain_body(self, tile):
        """The terrain as a plane or as tiles of height field about `tile` [m] wide.

        Tiles have their own bounding boxes, so the broadphase drops the ones a ray passes
        above: rays get much cheaper than against one world-sized height field.
        """
        t = self.terrain
        if t.is_plane:
            shape = pb.createCollisionShape(pb.GEOM_PLANE, physicsClientId=self.cid)
            self.terrain_uids.add(self.add(shape, (0, 0, 0), ObjectClass.GROUND, 'terrain'))
            return
        ny, nx = t.heights.shape
        n = max(2, int(round(tile / t.res)))
        for j0 in range(0, ny - 1, n):
            for i0 in range(0, nx - 1, n):
                h = t.heights[j0:min(j0 + n, ny - 1) + 1, i0:min(i0 + n, nx - 1) + 1]
                th, tw = h.shape
                shape = pb.createCollisionShape(
                    pb.GEOM_HEIGHTFIELD, meshScale=[t.res, t.res, 1.0],
                    heightfieldData=h.ravel().tolist(), numHeightfieldRows=tw,
                    numHeightfieldColumns=th, physicsClientId=self.cid)
                zmin, zmax = float(h.min()), float(h.max())
                if zmax - zmin < 1e-6:  # Bullet needs some height range
                    zmax = zmin + 1e-6
                centre = (t.x0 + (i0 + (tw - 1) / 2) * t.res, t.y0 + (j0 + (th - 1) / 2) * t.res,
                          (zmin + zmax) / 2)
                self.terrain_uids.add(self.add(shape, centre, ObjectClass.GROUND, 'terrain'))

    def _build_arrays(self):
        """The porous volumes and areas as arrays for the lidar model."""
        self.cyl_arr = np.array([c[:6] for c in self.cylinders]).reshape(-1, 6)
        self.cyl_class = np.array([c[6] for c in self.cylinders], dtype=np.uint8)
        self.cyl_height = np.array([c[7] for c in self.cylinders])
        self.sph_arr = np.array([s[:5] for s in self.spheres]).reshape(-1, 5)
        self.sph_class = np.array([s[5] for s in self.spheres], dtype=np.uint8)
        self.puddle_arr = np.array(self.puddles).reshape(-1, 3)
        self.ditch_arr = np.array([(d['x'], d['y'], math.hypot(d['length'], d['width']) / 2)
                                   for d in self.ditches]).reshape(-1, 3)
        # centres and radii of them all, for one near() test per scan
        parts = [(self.puddle_arr[:, :2], self.puddle_arr[:, 2]),
                 (self.ditch_arr[:, :2], self.ditch_arr[:, 2]),
                 (self.cyl_arr[:, :2], self.cyl_arr[:, 2]),
                 (self.sph_arr[:, :2], self.sph_arr[:, 3])]
        self.thing_xy = np.concatenate([c for c, _ in parts])
        self.thing_r = np.concatenate([r for _, r in parts])
        self.thing_split = np.cumsum([len(r) for _, r in parts])[:-1]

    def move_walkers(self, t):
        """Put every walker where it is at sim time t: kinematic (mass 0), so it goes its way
        whatever it touches and the robot is pushed off it. Its column for
        raycaster.sky_beams() goes with it."""
        for uid, o in self.walkers:
            x, y = walker_position(o, t)
            g = float(self.terrain.height_at(x, y))
            pb.resetBasePositionAndOrientation(uid, (x, y, g + o['height'] / 2), (0, 0, 0, 1),
                                               physicsClientId=self.cid)
            row = self.walker_tops.get(uid)
            if row is not None:
                self.object_tops[row] = (x, y, math.hypot(o['radius'], o['radius']) + TOP_MARGIN,
                                         g + o['height'] + TOP_MARGIN)

    def _build_tops(self):
        """Upper bounds of what rays can hit, for raycaster.sky_beams(): the terrain's highest
        vertex per block of about 1 m (its triangles lie below it) and each solid object's AABB."""
        t = self.terrain
        self.top_grid = None
        if not t.is_plane:
            ny, nx = t.heights.shape
            b = max(1, int(round(1.0 / t.res)))
            j0s, i0s = np.arange(0, ny - 1, b), np.arange(0, nx - 1, b)
            j1s, i1s = np.minimum(j0s + b, ny - 1), np.minimum(i0s + b, nx - 1)
            top = np.maximum.reduceat(np.maximum.reduceat(t.heights, j0s, axis=0), i0s, axis=1)
            # reduceat blocks end where the next begins: add the shared far edge row/column
            top = np.maximum(top, np.maximum.reduceat(t.heights[j1s], i0s, axis=1))
            top = np.maximum(top, np.maximum.reduceat(t.heights[:, i1s], j0s, axis=0))
            top = np.maximum(top, t.heights[np.ix_(j1s, i1s)])
            self.top_grid = top + TOP_MARGIN
            self.top_x = t.x0 + (i0s + i1s) / 2 * t.res
            self.top_y = t.y0 + (j0s + j1s) / 2 * t.res
            self.top_hd = math.hypot(b, b) / 2 * t.res + TOP_MARGIN
        tops = []
        for uid in self.body_info:
            if uid in self.terrain_uids or uid in self.grass_bodies:  # rays pass through grass
                continue
            if any(uid == w for w, _ in self.walkers):
                self.walker_tops[uid] = len(tops)
            lo, hi = pb.getAABB(uid, physicsClientId=self.cid)
            tops.append(((lo[0] + hi[0]) / 2, (lo[1] + hi[1]) / 2,
                         math.hypot(hi[0] - lo[0], hi[1] - lo[1]) / 2 + TOP_MARGIN,
                         hi[2] + TOP_MARGIN))
        self.object_tops = np.array(tops).reshape(-1, 4)

    def terrain_tops(self):
        """The terrain's bounds as raycaster.sky_beams() takes them (None: a plane)."""
        if self.top_grid is None:
            return None
        return self.top_grid, self.top_x, self.top_y, self.top_hd


# --- one builder per object class of the world file (schema: world.py) -----------------------
def build_rock(scene, o):
    """A convex hull of 48 random points of a squashed sphere, sunk a fifth into the ground."""
    rs = np.random.RandomState(o['seed'])
    v = rs.normal(size=(48, 3))
    v /= np.linalg.norm(v, axis=1, keepdims=True)
    v *= rs.uniform(0.8, 1.1, size=(48, 1))
    v[:, 2] = np.maximum(v[:, 2], -0.6)
    v *= np.asarray(o['size']) / 2.0
    shape = pb.createCollisionShape(pb.GEOM_MESH, vertices=v.tolist(), physicsClientId=scene.cid)
    z = scene.ground_min(o['x'], o['y'], max(o['size'][:2]) / 2) + 0.2 * o['size'][2]
    scene.add(shape, (o['x'], o['y'], z), ObjectClass.ROCK, o['name'],
              pb.getQuaternionFromEuler((0, 0, o['yaw'])))


def build_tree(scene, o):
    """A solid trunk and a porous canopy sphere."""
    g = float(scene.terrain.height_at(o['x'], o['y']))
    r = o['trunk_radius']
    z_lo = scene.ground_min(o['x'], o['y'], r) - 0.3
    z_hi = g + o['trunk_height']
    shape = pb.createCollisionShape(pb.GEOM_CYLINDER, radius=r, height=z_hi - z_lo,
                                    physicsClientId=scene.cid)
    scene.add(shape, (o['x'], o['y'], (z_lo + z_hi) / 2), ObjectClass.TRUNK, o['name'])
    scene.spheres.append((o['x'], o['y'], g + o['canopy_height'], o['canopy_radius'],
                          o['canopy_density'], ObjectClass.CANOPY))


def build_grass(scene, o):
    """A cylinder the robot pushes through (rays do not see it) and a porous lidar volume."""
    g = float(scene.terrain.height_at(o['x'], o['y']))
    z_lo = scene.ground_min(o['x'], o['y'], o['radius']) - 0.3
    z_hi = g + o['height']
    shape = pb.createCollisionShape(pb.GEOM_CYLINDER, radius=o['radius'], height=z_hi - z_lo,
                                    physicsClientId=scene.cid)
    uid = scene.add(shape, (o['x'], o['y'], (z_lo + z_hi) / 2), ObjectClass.GRASS, o['name'],
                    group=GRASS)
    scene.grass_bodies.add(uid)
    # the lidar volume reaches the local grass top (checked per return)
    zmax = max(z_hi, float(np.max(scene.terrain.height_at(
        o['x'] + o['radius'] * np.cos(np.linspace(0, 6.3, 8)),
        o['y'] + o['radius'] * np.sin(np.linspace(0, 6.3, 8))))) + o['height'])
    scene.cylinders.append((o['x'], o['y'], o['radius'], z_lo, zmax, o['density'],
                            ObjectClass.GRASS, o['height']))


def _polyline_wall(object_class):
    def build(scene, o):
        """Boxes of at most 2 m along each segment of the polyline, following the terrain."""
        pts = np.asarray(o['points'])
        for a, b in zip(pts[:-1], pts[1:]):
            length = float(np.linalg.norm(b - a))
            if length < 1e-6:
                continue
            n = max(1, int(math.ceil(length / 2.0)))
            yaw = math.atan2(b[1] - a[1], b[0] - a[0])
            for k in range(n):
                m = a + (b - a) * (k + 0.5) / n
                half = length / n / 2
                ends_x = m[0] + np.array([-1, 1]) * half * math.cos(yaw)
                ends_y = m[1] + np.array([-1, 1]) * half * math.sin(yaw)
                g = float(scene.terrain.height_at(m[0], m[1]))
                z_lo = float(min(g, np.min(scene.terrain.height_at(ends_x, ends_y)))) - 0.3
                z_hi = g + o['height']
                shape = pb.createCollisionShape(
                    pb.GEOM_BOX, halfExtents=[half + o['thickness'] / 2, o['thickness'] / 2,
                                              (z_hi - z_lo) / 2], physicsClientId=scene.cid)
                scene.add(shape, (m[0], m[1], (z_lo + z_hi) / 2), object_class, o['name'],
                          pb.getQuaternionFromEuler((0, 0, yaw)))
    return build


def _base(scene, o, radius):
    """Bottom and top z of a box or cylinder standing at o['z'] above the terrain (sunk 0.3 m
    where it stands on it)."""
    z_lo = scene.ground_min(o['x'], o['y'], radius) + o['z'] - (0.3 if o['z'] <= 0 else 0.0)
    return z_lo, float(scene.terrain.height_at(o['x'], o['y'])) + o['z']


def build_box(scene, o):
    sx, sy, sz = o['size']
    z_lo, z0 = _base(scene, o, math.hypot(sx, sy) / 2)
    z_hi = z0 + sz
    shape = pb.createCollisionShape(pb.GEOM_BOX, halfExtents=[sx / 2, sy / 2, (z_hi - z_lo) / 2],
                                    physicsClientId=scene.cid)
    scene.add(shape, (o['x'], o['y'], (z_lo + z_hi) / 2), ObjectClass.BOX, o['name'],
              pb.getQuaternionFromEuler((0, 0, o['yaw'])))


def build_cylinder(scene, o):
    z_lo, z0 = _base(scene, o, o['radius'])
    z_hi = z0 + o['height']
    shape = pb.createCollisionShape(pb.GEOM_CYLINDER, radius=o['radius'], height=z_hi - z_lo,
                                    physicsClientId=scene.cid)
    scene.add(shape, (o['x'], o['y'], (z_lo + z_hi) / 2), ObjectClass.CYLINDER, o['name'])


def build_walker(scene, o):
    """A capsule placed by Scene.move_walkers()."""
    shape = pb.createCollisionShape(pb.GEOM_CAPSULE, radius=o['radius'],
                                    height=o['height'] - 2 * o['radius'], physicsClientId=scene.cid)
    scene.walkers.append((scene.add(shape, (0, 0, 0), ObjectClass.WALKER, o['name']), o))


def build_puddle(scene, o):
    """No body: a disc of ground that swallows the beam."""
    scene.puddles.append((o['x'], o['y'], o['radius']))


def build_ditch(scene, o):
    """No body (world.py carves it into the terrain): ground relabelled DITCH."""
    scene.ditches.append(o)


BUILDERS = {'rock': build_rock, 'tree': build_tree, 'grass': build_grass,
            'fence': _polyline_wall(ObjectClass.FENCE),
            'barrier': _polyline_wall(ObjectClass.BARRIER),
            'box': build_box, 'cylinder': build_cylinder, 'walker': build_walker,
            'puddle': build_puddle, 'ditch': build_ditch}

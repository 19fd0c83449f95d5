"""Our renderer's image model written out directly in Python, as an oracle for POV-Ray exports.

Written from the model's specification (pinhole camera through pixel centres,
Phong per point light with shadow feelers, mirror reflection to max_depth,
8-bit sRGB output), not from tools/scene2pov.py, so it checks the export
independently. Defaults are the scene format's, read where used.
"""

import math

RAY_EPSILON = 1e-6  # nearest accepted hit along secondary rays


def add(a, b):
    return [a[0] + b[0], a[1] + b[1], a[2] + b[2]]


def sub(a, b):
    return [a[0] - b[0], a[1] - b[1], a[2] - b[2]]


def mul(a, s):
    return [a[0] * s, a[1] * s, a[2] * s]


def hadamard(a, b):
    return [a[0] * b[0], a[1] * b[1], a[2] * b[2]]


def dot(a, b):
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


def cross(a, b):
    return [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]


def normalize(a):
    return mul(a, 1.0 / math.sqrt(dot(a, a)))


def srgb8(linear):
    """IEC 61966-2-1 encoding of a clamped linear value, rounded to 8 bits."""
    c = min(max(linear, 0.0), 1.0)
    encoded = 12.92 * c if c <= 0.0031308 else 1.055 * c ** (1.0 / 2.4) - 0.055
    return int(encoded * 255.0 + 0.5)


def srgb8_colour(colour):
    return tuple(srgb8(c) for c in colour)


class PinholeCamera:
    """forward = normalize(look_at - eye), right = normalize(cross(forward, up)), up' = cross(right, forward)."""

    def __init__(self, camera, width, height):
        self.eye = camera["eye"]
        self.forward = normalize(sub(camera["look_at"], self.eye))
        self.right = normalize(cross(self.forward, camera.get("up", [0, 1, 0])))
        self.up = cross(self.right, self.forward)
        self.tan_half = math.tan(math.radians(camera.get("fov_y_deg", 45)) / 2.0)
        self.width, self.height = width, height

    def ray(self, i, j):
        """Ray through the centre of pixel (i, j), column i from the left, row j from the top."""
        a = (2.0 * (i + 0.5) / self.width - 1.0) * self.tan_half * self.width / self.height
        b = (1.0 - 2.0 * (j + 0.5) / self.height) * self.tan_half
        return self.eye, normalize(add(self.forward, add(mul(self.right, a), mul(self.up, b))))

    def project(self, point):
        """Continuous pixel coordinates (x, y) of a point in front of the camera; pixel (i, j) spans [i, i+1)."""
        d = sub(point, self.eye)
        depth = dot(d, self.forward)
        a = dot(d, self.right) / depth / (self.tan_half * self.width / self.height)
        b = dot(d, self.up) / depth / self.tan_half
        return (a + 1.0) * self.width / 2.0, (1.0 - b) * self.height / 2.0

    def pixel_of(self, point):
        x, y = self.project(point)
        return int(math.floor(x)), int(math.floor(y))


def intersect_sphere(obj, origin, direction, t_min):
    """Nearest t > t_min of |o + t d - c| = r, with d unit length; None if missed."""
    oc = sub(origin, obj["center"])
    b = dot(oc, direction)
    c = dot(oc, oc) - obj["radius"] ** 2
    disc = b * b - c
    if disc < 0.0:
        return None
    root = math.sqrt(disc)
    for t in (-b - root, -b + root):
        if t > t_min:
            return t, normalize(sub(add(origin, mul(direction, t)), obj["center"]))
    return None


def intersect_triangle(obj, origin, direction, t_min):
    """Moller-Trumbore ray/triangle test (J. Graphics Tools 2(1), 1997)."""
    v0, v1, v2 = obj["vertices"]
    e1, e2 = sub(v1, v0), sub(v2, v0)
    p = cross(direction, e2)
    det = dot(e1, p)
    if abs(det) < 1e-14:
        return None
    s = sub(origin, v0)
    u = dot(s, p) / det
    q = cross(s, e1)
    v = dot(direction, q) / det
    t = dot(e2, q) / det
    if u < 0.0 or v < 0.0 or u + v > 1.0 or t <= t_min:
        return None
    return t, normalize(cross(e1, e2))


def intersect_cylinder(obj, origin, direction, t_min):
    """Finite cylinder: the quadric wall between the end planes, plus both end discs when capped."""
    base, top, radius = obj["base"], obj["top"], obj["radius"]
    axis_vector = sub(top, base)
    length = math.sqrt(dot(axis_vector, axis_vector))
    axis = mul(axis_vector, 1.0 / length)
    hits = []
    # Wall: remove the axial component, then solve |o_perp + t d_perp| = r.
    oc = sub(origin, base)
    d_perp = sub(direction, mul(axis, dot(direction, axis)))
    o_perp = sub(oc, mul(axis, dot(oc, axis)))
    a = dot(d_perp, d_perp)
    if a > 1e-14:
        b = dot(o_perp, d_perp)
        c = dot(o_perp, o_perp) - radius * radius
        disc = b * b - a * c
        if disc >= 0.0:
            root = math.sqrt(disc)
            for t in ((-b - root) / a, (-b + root) / a):
                height = dot(add(oc, mul(direction, t)), axis)
                if t > t_min and 0.0 <= height <= length:
                    normal = mul(add(o_perp, mul(d_perp, t)), 1.0 / radius)
                    hits.append((t, normal))
    # Caps: planes through base and top with normal along the axis.
    if obj.get("caps", True) and abs(dot(direction, axis)) > 1e-14:
        for centre, normal in ((base, mul(axis, -1.0)), (top, axis)):
            t = dot(sub(centre, origin), axis) / dot(direction, axis)
            offset = sub(add(origin, mul(direction, t)), centre)
            if t > t_min and dot(offset, offset) <= radius * radius:
                hits.append((t, normal))
    return min(hits, key=lambda hit: hit[0]) if hits else None


INTERSECTORS = {"sphere": intersect_sphere, "triangle": intersect_triangle, "cylinder": intersect_cylinder}


class ReferenceScene:
    def __init__(self, scene, width=None, height=None, max_depth=None):
        render = scene.get("render", {})
        self.width = width or render.get("width", 640)
        self.height = height or render.get("height", 480)
        self.max_depth = max_depth if max_depth is not None else render.get("max_depth", 5)
        self.background = render.get("background", [0, 0, 0])
        self.ambient = render.get("ambient", [1, 1, 1])
        self.lights = [(light["position"], light.get("intensity", [1, 1, 1])) for light in scene.get("lights", [])]
        self.materials = {name: {
            "ka": m.get("ka", [0.1] * 3), "kd": m.get("kd", [0.7] * 3), "ks": m.get("ks", [0, 0, 0]),
            "shininess": m.get("shininess", 32), "reflectivity": m.get("reflectivity", 0),
        } for name, m in scene.get("materials", {}).items()}
        self.objects = scene["objects"]
        self.camera = PinholeCamera(scene["camera"], self.width, self.height)

    def nearest_hit(self, origin, direction, t_min, t_max=math.inf):
        best = None
        for obj in self.objects:
            hit = INTERSECTORS[obj["type"]](obj, origin, direction, t_min)
            if hit and hit[0] < t_max and (best is None or hit[0] < best[0]):
                best = (hit[0], hit[1], obj)
        return best

    def shade(self, origin, direction, depth):
        """Linear colour along a unit ray; depth counts bounces after the primary hit."""
        hit = self.nearest_hit(origin, direction, RAY_EPSILON if depth > 0 else 0.0)
        if hit is None:
            return list(self.background)
        t, normal, obj = hit
        m = self.materials[obj["material"]]
        point = add(origin, mul(direction, t))
        if dot(normal, direction) > 0.0:
            normal = mul(normal, -1.0)  # normals face the incoming ray
        view = mul(direction, -1.0)
        colour = hadamard(m["ka"], self.ambient)
        for position, intensity in self.lights:
            to_light = sub(position, point)
            distance = math.sqrt(dot(to_light, to_light))
            l = mul(to_light, 1.0 / distance)
            if self.nearest_hit(point, l, RAY_EPSILON, distance) is not None:
                continue  # shadow feeler blocked
            diffuse = max(0.0, dot(normal, l))
            h = normalize(add(view, l))
            specular = max(0.0, dot(normal, h)) ** m["shininess"]
            colour = add(colour, add(mul(hadamard(m["kd"], intensity), diffuse),
                                     mul(hadamard(m["ks"], intensity), specular)))
        if m["reflectivity"] > 0.0 and depth < self.max_depth:
            reflected = sub(direction, mul(normal, 2.0 * dot(direction, normal)))
            colour = add(colour, mul(self.shade(point, reflected, depth + 1), m["reflectivity"]))
        return colour

    def pixel_linear(self, i, j):
        origin, direction = self.camera.ray(i, j)
        return self.shade(origin, direction, 0)

    def pixel(self, i, j):
        return srgb8_colour(self.pixel_linear(i, j))

    def render(self):
        return [[self.pixel(i, j) for i in range(self.width)] for j in range(self.height)]

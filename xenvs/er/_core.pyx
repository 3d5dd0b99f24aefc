# cython: language_level=3, boundscheck=False, wraparound=False, cdivision=True, initializedcheck=False
"""The compiled core of evorobotpy2's C++ worlds (:mod:`xenvs.er`): GSL's ``taus2``
generator, the double pole's dynamics, the robot world's motion, collisions and sensors,
and each environment's step, written from evorobotpy2's ``lib/*.cpp`` facts (the modules'
docstrings are the specifications; this is their arithmetic, in the same order, so that
the recordings of ``tests/data/er`` are reproduced).

Invariants: every random number comes from the core's own ``Taus2``, in evorobotpy2's
order; a core's whole state is plain numbers and arrays, so a core pickles whole
(``__reduce__``); observations are float32 copies, never views of the core's buffers.
"""

cimport cython
cimport numpy as cnp
from libc.math cimport atan, atan2, cos, fabs, floor, log, sin, sqrt, M_PI
from libc.stdint cimport uint32_t

import numpy as np

cnp.import_array()

cdef double PI2 = 2.0 * M_PI


# ---------------------------------------------------------------------- GSL's taus2
# 2**-32: GSL divides by 2**32; multiplying by its exact inverse gives the same doubles
cdef double TWO_M32 = 2.3283064365386963e-10


@cython.final
cdef class Taus2:
    """One ``taus2`` stream (see :mod:`xenvs.er.taus2`)."""

    cdef public uint32_t s1, s2, s3

    def __init__(self, seed=0):
        self.set(seed)

    cpdef void set(self, seed):
        cdef unsigned long long s = (<unsigned long long>int(seed)) & 0xFFFFFFFF
        if s == 0:
            s = 1
        cdef uint32_t a = <uint32_t>((69069 * s) & 0xFFFFFFFF)
        if a < 2:
            a += 2
        cdef uint32_t b = <uint32_t>((69069 * <unsigned long long>a) & 0xFFFFFFFF)
        if b < 8:
            b += 8
        cdef uint32_t c = <uint32_t>((69069 * <unsigned long long>b) & 0xFFFFFFFF)
        if c < 16:
            c += 16
        self.s1, self.s2, self.s3 = a, b, c
        cdef int i
        for i in range(6):
            self.next()

    cdef inline uint32_t next(self) noexcept:
        cdef uint32_t s1 = self.s1, s2 = self.s2, s3 = self.s3
        s1 = ((s1 & 4294967294u) << 12) ^ (((s1 << 13) ^ s1) >> 19)
        s2 = ((s2 & 4294967288u) << 4) ^ (((s2 << 2) ^ s2) >> 25)
        s3 = ((s3 & 4294967280u) << 17) ^ (((s3 << 3) ^ s3) >> 11)
        self.s1, self.s2, self.s3 = s1, s2, s3
        return s1 ^ s2 ^ s3

    cpdef unsigned long get(self):
        return self.next()

    cpdef double uniform(self):
        return self.next() * TWO_M32

    cdef inline double uniform_pos(self) noexcept:
        cdef double x = 0.0
        while x == 0.0:
            x = self.next() * TWO_M32
        return x

    cpdef unsigned long uniform_int(self, unsigned long n):
        if n == 0 or n > 4294967295u:
            raise ValueError(f"uniform_int: n must be in [1, 2**32 - 1], got {n}")
        cdef unsigned long scale = 4294967295u // n
        cdef unsigned long k
        while True:
            k = self.next() // scale
            if k < n:
                return k

    cpdef double flat(self, double a, double b):
        cdef double u = self.next() * TWO_M32
        return a * (1.0 - u) + b * u

    cpdef double gaussian(self, double sigma):
        cdef double x, y, r2
        while True:
            x = -1.0 + 2.0 * self.uniform_pos()
            y = -1.0 + 2.0 * self.uniform_pos()
            r2 = x * x + y * y
            if r2 <= 1.0 and r2 != 0.0:
                return sigma * y * sqrt(-2.0 * log(r2) / r2)

    def __reduce__(self):
        return (_taus2_from, (self.s1, self.s2, self.s3))


def _taus2_from(s1, s2, s3):
    r = Taus2(1)
    r.s1, r.s2, r.s3 = s1, s2, s3
    return r


cdef inline cnp.ndarray _vector(int n):
    cdef cnp.npy_intp dims = n
    return cnp.PyArray_EMPTY(1, &dims, cnp.NPY_FLOAT32, 0)


cdef inline cnp.ndarray _actions(object action, int n):
    """``action`` as a contiguous float32 vector of at least ``n`` values (itself when it
    is one already: the common case costs no copy)."""
    cdef cnp.ndarray arr
    if (cnp.PyArray_Check(action) and cnp.PyArray_TYPE(<cnp.ndarray>action) == cnp.NPY_FLOAT32
            and cnp.PyArray_IS_C_CONTIGUOUS(<cnp.ndarray>action)
            and cnp.PyArray_SIZE(<cnp.ndarray>action) >= n):
        return <cnp.ndarray>action
    arr = np.ascontiguousarray(action, dtype=np.float32).reshape(-1)
    if cnp.PyArray_SIZE(arr) < n:
        raise ValueError(f"action must have {n} values, got {cnp.PyArray_SIZE(arr)}")
    return arr


cdef inline const float *_data(cnp.ndarray arr) noexcept:
    return <const float *>cnp.PyArray_DATA(arr)


cdef class CompiledCore:
    """A core whose ``reset`` and ``step`` run from C buffers too (``_core.pxd``), so that a
    compiled rollout steps it and a network without Python between them; ``reset`` and
    ``step`` are these, on fresh arrays. ``nobs = 0``: a core without them."""

    cdef int c_reset(self, object seed, float *obs) except -1:
        raise NotImplementedError

    cdef int c_step(self, const float *action, float *obs, double *reward) except -1:
        raise NotImplementedError

    def reset(self, seed=None):
        cdef cnp.ndarray out = _vector(self.nobs)
        self.c_reset(seed, <float *>cnp.PyArray_DATA(out))
        return out

    def step(self, action):
        cdef cnp.ndarray a = _actions(action, self.nact)
        cdef cnp.ndarray obs = _vector(self.nobs)
        cdef double reward
        cdef int done = self.c_step(_data(a), <float *>cnp.PyArray_DATA(obs), &reward)
        return obs, reward, bool(done)


# ---------------------------------------------------------------------- the double pole
# Constants the C compiler sees as such (a module's cdef double is a variable it reloads):
# it folds their products, exactly as the step computed them at run time.
cdef extern from *:
    """
    #define DP_MASSPOLE_1 0.1
    #define DP_LENGTH_1 0.5
    #define DP_MASSPOLE_2 0.05
    #define DP_LENGTH_2 0.25
    #define DP_MUP 0.000002
    #define DP_GRAVITY (-9.8)
    #define DP_MASSCART 1.0
    #define DP_FORCE_MAG 10.0
    #define DP_TAU 0.01
    #define DP_THIRTY_SIX_DEGREES 0.628329
    #define DP_TRACK_EDGE 2.4
    """
    const double MASSPOLE_1 "DP_MASSPOLE_1"
    const double LENGTH_1 "DP_LENGTH_1"
    const double MASSPOLE_2 "DP_MASSPOLE_2"
    const double LENGTH_2 "DP_LENGTH_2"
    const double MUP "DP_MUP"
    const double GRAVITY "DP_GRAVITY"
    const double MASSCART "DP_MASSCART"
    const double FORCE_MAG "DP_FORCE_MAG"
    const double TAU "DP_TAU"
    const double THIRTY_SIX_DEGREES "DP_THIRTY_SIX_DEGREES"
    const double TRACK_EDGE "DP_TRACK_EDGE"

cdef double[6] STATE_RANGES = [1.944, 1.215, 0.10472, 0.135088, 0.10472, 0.135088]


cdef inline void _derivatives(double force, double *st, double *d) noexcept nogil:
    cdef double c1 = cos(st[2]), s1 = sin(st[2]), c2 = cos(st[4]), s2 = sin(st[4])
    cdef double gs1 = GRAVITY * s1, gs2 = GRAVITY * s2
    cdef double ml1 = LENGTH_1 * MASSPOLE_1, ml2 = LENGTH_2 * MASSPOLE_2
    cdef double t1 = MUP * st[3] / ml1, t2 = MUP * st[5] / ml2
    cdef double fi1 = ml1 * st[3] * st[3] * s1 + 0.75 * MASSPOLE_1 * c1 * (t1 + gs1)
    cdef double fi2 = ml2 * st[5] * st[5] * s2 + 0.75 * MASSPOLE_2 * c2 * (t2 + gs2)
    cdef double mi1 = MASSPOLE_1 * (1 - 0.75 * c1 * c1)
    cdef double mi2 = MASSPOLE_2 * (1 - 0.75 * c2 * c2)
    d[1] = (force * FORCE_MAG + fi1 + fi2) / (mi1 + mi2 + MASSCART)
    d[3] = -0.75 * (d[1] * c1 + gs1 + t1) / LENGTH_1
    d[5] = -0.75 * (d[1] * c2 + gs2 + t2) / LENGTH_2


cdef inline void _rk4(double f, double *y, double *dydx) noexcept nogil:
    """One 4th-order Runge-Kutta step of TAU, ``y`` updated in place."""
    cdef double hh = TAU * 0.5, h6 = TAU / 6.0
    cdef double dym[6]
    cdef double dyt[6]
    cdef double yt[6]
    cdef int i
    for i in range(6):
        yt[i] = y[i] + hh * dydx[i]
    _derivatives(f, yt, dyt)
    dyt[0] = yt[1]; dyt[2] = yt[3]; dyt[4] = yt[5]
    for i in range(6):
        yt[i] = y[i] + hh * dyt[i]
    _derivatives(f, yt, dym)
    dym[0] = yt[1]; dym[2] = yt[3]; dym[4] = yt[5]
    for i in range(6):
        yt[i] = y[i] + TAU * dym[i]
        dym[i] += dyt[i]
    _derivatives(f, yt, dyt)
    dyt[0] = yt[1]; dyt[2] = yt[3]; dyt[4] = yt[5]
    for i in range(6):
        y[i] = y[i] + h6 * (dydx[i] + dyt[i] + 2.0 * dym[i])


cdef class DpoleCore(CompiledCore):
    """The double pole's state and step (:mod:`xenvs.er.dpole`)."""

    cdef public Taus2 rng
    cdef double st[6]

    def __init__(self):
        self.rng = Taus2(0)
        self.nobs, self.nact = 3, 1

    @property
    def state(self):
        return [self.st[i] for i in range(6)]

    @state.setter
    def state(self, values):
        cdef int i
        for i in range(6):
            self.st[i] = values[i]

    cdef void _obs_into(self, float *o) noexcept:
        o[0] = <float>(self.st[0] / 4.8)
        o[1] = <float>(self.st[2] / 0.52)
        o[2] = <float>(self.st[4] / 0.52)

    cdef int c_reset(self, object seed, float *obs) except -1:
        if seed is not None:
            self.rng.set(seed)
        cdef int i
        for i in range(6):
            self.st[i] = self.rng.flat(-STATE_RANGES[i], STATE_RANGES[i])
        self._obs_into(obs)
        return 0

    cdef int c_step(self, const float *action, float *obs, double *reward) except -1:
        cdef double f = action[0]
        cdef double dydx[6]
        cdef int k
        for k in range(2):
            dydx[0] = self.st[1]; dydx[2] = self.st[3]; dydx[4] = self.st[5]
            _derivatives(f, self.st, dydx)
            _rk4(f, self.st, dydx)
        cdef bint out = (fabs(self.st[0]) > TRACK_EDGE or fabs(self.st[2]) > THIRTY_SIX_DEGREES
                         or fabs(self.st[4]) > THIRTY_SIX_DEGREES)
        self._obs_into(obs)
        reward[0] = 0.0 if out else 1.0
        return 1 if out else 0

    def __reduce__(self):
        return (_dpole_from, (self.rng, self.state))


def _dpole_from(rng, state):
    core = DpoleCore()
    core.rng = rng
    core.state = state
    return core


# ---------------------------------------------------------------------- the robot world
cdef enum:
    WALL = 0
    CYLINDER = 1
    SCYLINDER = 2
    MAXOBJ = 8


cdef struct Robot:
    int idn
    int wheels
    double x, y, dir, left, right, dx, dy
    double radius, axle, max_speed


cdef struct Obj:
    int kind
    double x, y, x2, y2, r


cdef inline int c_round(double x) noexcept nogil:
    """C's round(): halves away from zero."""
    return <int>(floor(x + 0.5)) if x >= 0 else -<int>(floor(-x + 0.5))


cdef inline double angv(double x1, double y1, double x2, double y2) noexcept nogil:
    return atan2(y2 - y1, x2 - x1) + M_PI


cdef inline double mangrelr(double absolute, double orient) noexcept nogil:
    cdef double relative = absolute - orient
    if relative < 0.0:
        relative += PI2
    return relative


cdef inline void _wall_point(const Obj *ob, double x, double y, double *px, double *py) noexcept nogil:
    px[0] = x if (x >= ob.x and x <= ob.x2) else ob.x
    py[0] = y if (y >= ob.y and y <= ob.y2) else ob.y


cdef class Tables:
    """A robot kind's sampled tables: wall, cylinder, small cylinder
    (``[distance, angle, sensor]`` float32), each with its first distance and step."""

    cdef float[:, :, ::1] wall, cyl, scyl
    cdef int wall_start, wall_step, cyl_start, cyl_step, scyl_start, scyl_step
    cdef public object source  # the Python tables, for pickling

    def __init__(self, wall, cylinder, scylinder):
        self.source = (wall, cylinder, scylinder)
        self.wall, self.wall_start, self.wall_step = wall.data, wall.start, wall.step
        self.cyl, self.cyl_start, self.cyl_step = cylinder.data, cylinder.start, cylinder.step
        self.scyl, self.scyl_start, self.scyl_step = scylinder.data, scylinder.start, scylinder.step

    def __reduce__(self):
        return (Tables, self.source)


cdef int move(Robot *ro, double a0, double a1, const Obj *objs, int nobj, Robot *robots,
              int nrob) noexcept nogil:
    """One step of differential drive, then the collision check (see :mod:`xenvs.er.world`)."""
    cdef double olddir = ro.dir, speed = ro.max_speed * 0.1, half = M_PI / 2.0
    cdef double dx, dy, turn, pivot, dspeed, dturn, gain, px, py, dist
    cdef int n, collided = 0
    if ro.wheels == 0:
        ro.left = a0 * speed
        ro.right = a1 * speed
    else:
        dspeed = ((a0 + 1.0) / 2.0) * speed
        dturn = (a1 + 1.0) / 2.0
        gain = 4.0 if ro.wheels == 1 else 1.0
        if dturn < 0.5:
            ro.left = dspeed * (1.0 - (0.5 - dturn) * gain)
            ro.right = dspeed
        else:
            ro.left = dspeed
            ro.right = dspeed * (1.0 - (dturn - 0.5) * gain)
    if fabs(ro.left - ro.right) < 0.00001:
        dx = cos(ro.dir) * ro.right
        dy = sin(ro.dir) * ro.right
    elif ro.left < ro.right:
        turn = (ro.right - ro.left) / ro.axle
        ro.dir += turn
        pivot = ro.left / turn + ro.axle / 2.0
        dx = (cos(ro.dir - half) - cos(olddir - half)) * pivot
        dy = (sin(ro.dir - half) - sin(olddir - half)) * pivot
    else:
        turn = (ro.left - ro.right) / ro.axle
        ro.dir -= turn
        pivot = ro.right / turn + ro.axle / 2.0
        dx = (cos(ro.dir + half) - cos(olddir + half)) * pivot
        dy = (sin(ro.dir + half) - sin(olddir + half)) * pivot
    ro.x += dx
    ro.y += dy
    ro.dx = dx
    ro.dy = dy
    for n in range(nobj):
        if objs[n].kind == WALL:
            _wall_point(&objs[n], ro.x, ro.y, &px, &py)
            dist = sqrt((ro.x - px) * (ro.x - px) + (ro.y - py) * (ro.y - py)) - ro.radius
        elif objs[n].kind == CYLINDER or objs[n].kind == SCYLINDER:
            dist = (sqrt((ro.x - objs[n].x) * (ro.x - objs[n].x) + (ro.y - objs[n].y) * (ro.y - objs[n].y))
                    - (ro.radius + objs[n].r))
        else:
            continue
        if dist <= 0.0:
            collided = -n - 1
    for n in range(nrob):
        if robots[n].idn != ro.idn:
            dist = (sqrt((ro.x - robots[n].x) * (ro.x - robots[n].x)
                         + (ro.y - robots[n].y) * (ro.y - robots[n].y)) - ro.radius * 2.0)
            if dist < 0.0:
                collided = robots[n].idn + 1
    if collided:
        ro.dir = olddir
        ro.x -= dx
        ro.y -= dy
    if ro.dir >= PI2:
        ro.dir -= PI2
    if ro.dir < 0.0:
        ro.dir += PI2
    return collided


cdef inline int _relang(double angle) noexcept nogil:
    cdef int r = c_round(angle / PI2 * 180.0)
    return 0 if r == 180 else r


cdef inline void _add(float *act, float[:, :, ::1] t, int idist, int relang) noexcept nogil:
    cdef int s
    if idist < 0:
        idist = 0
    if idist >= t.shape[0]:
        idist = t.shape[0] - 1
    for s in range(8):
        act[s] += t[idist, relang, s]


cdef void infrared(const Robot *ro, const Obj *objs, int nobj, const Robot *robots, int nrob,
                   Tables tb, float *act) noexcept:
    """The eight sampled infrared readings, summed in single precision, capped at 1."""
    cdef int n, s
    cdef double px, py, dist, angle
    for s in range(8):
        act[s] = 0.0
    for n in range(nobj):
        if objs[n].kind == WALL:
            _wall_point(&objs[n], ro.x, ro.y, &px, &py)
            dist = sqrt((ro.x - px) * (ro.x - px) + (ro.y - py) * (ro.y - py))
            if dist < tb.wall_start + ro.radius + tb.wall.shape[0] * tb.wall_step:
                angle = mangrelr(angv(px, py, ro.x, ro.y), ro.dir)
                if angle > PI2:
                    angle -= PI2
                _add(act, tb.wall, c_round((dist - ro.radius - tb.wall_start) / tb.wall_step),
                     _relang(angle))
        elif objs[n].kind == SCYLINDER:
            dist = (sqrt((ro.x - objs[n].x) * (ro.x - objs[n].x) + (ro.y - objs[n].y) * (ro.y - objs[n].y))
                    - (ro.radius + objs[n].r - tb.scyl_start))
            angle = mangrelr(angv(objs[n].x, objs[n].y, ro.x, ro.y), ro.dir)
            if dist < tb.scyl.shape[0] * tb.scyl_step:
                _add(act, tb.scyl, c_round(dist / tb.scyl_step), _relang(angle))
        elif objs[n].kind == CYLINDER:
            dist = (sqrt((ro.x - objs[n].x) * (ro.x - objs[n].x) + (ro.y - objs[n].y) * (ro.y - objs[n].y))
                    - (ro.radius + objs[n].r - tb.cyl_start))
            angle = mangrelr(angv(objs[n].x, objs[n].y, ro.x, ro.y), ro.dir)
            if dist < tb.cyl.shape[0] * tb.cyl_step:
                _add(act, tb.cyl, c_round(dist / tb.cyl_step), _relang(angle))
    for n in range(nrob):
        if robots[n].idn == ro.idn:
            continue
        dist = (sqrt((ro.x - robots[n].x) * (ro.x - robots[n].x) + (ro.y - robots[n].y) * (ro.y - robots[n].y))
                - ro.radius * 2.0)
        angle = mangrelr(angv(robots[n].x, robots[n].y, ro.x, ro.y), ro.dir)
        if angle > PI2:
            angle -= PI2
        if dist < tb.cyl.shape[0] * tb.cyl_step:
            # evorobotpy2 scales this distance by the wall table's step
            _add(act, tb.cyl, c_round(dist / tb.wall_step), _relang(angle))
    for s in range(8):
        if act[s] > 1.0:
            act[s] = 1.0


cdef void camera(const Robot *ro, const Robot *robots, int nrob, double *sectors, double *blob,
                 double *angle_out, double *dist_out) noexcept nogil:
    """The marXbot's camera seeing the other robot (see :func:`xenvs.er.world.camera`)."""
    cdef double pi8 = PI2 / 8.0, angle = 0.0, dist = 0.0, centre, b
    cdef int n, s
    for s in range(8):
        sectors[s] = 0.0
    for n in range(nrob):
        if robots[n].idn == ro.idn:
            continue
        dist = sqrt((ro.x - robots[n].x) * (ro.x - robots[n].x) + (ro.y - robots[n].y) * (ro.y - robots[n].y))
        angle = mangrelr(angv(robots[n].x, robots[n].y, ro.x, ro.y), ro.dir)
        centre = PI2 / 16.0
        for s in range(8):
            b = angle
            if s == 0 and angle > M_PI:
                b = angle - PI2
            if s == 7 and angle < M_PI:
                b = angle + PI2
            if fabs(b - centre) < pi8:
                sectors[s] = 1.0 - fabs(b - centre) / pi8
            centre += pi8
    blob[0] = (M_PI / 2.0 - atan(dist / ro.radius)) * 2.0
    angle_out[0] = angle
    dist_out[0] = dist


cdef void ground(const Robot *ro, double worldx, double worldy, double *out) noexcept nogil:
    """The marXbot's four ground sensors (see :func:`xenvs.er.world.ground_gradient`)."""
    cdef double wx = worldx / 2.0, wy = worldy / 2.0
    cdef double maxdist = sqrt(wx * wx + wy * wy), reach = ro.radius * 0.9, x, y, mean
    cdef double shades[4]
    cdef double offsets[4]
    offsets[0] = -0.0872; offsets[1] = 0.0872
    offsets[2] = -0.0872 + M_PI; offsets[3] = 0.0872 + M_PI
    cdef int s
    for s in range(4):
        x = ro.x + cos(ro.dir + offsets[s]) * reach
        y = ro.y + sin(ro.dir + offsets[s]) * reach
        shades[s] = sqrt((x - wx) * (x - wx) + (y - wy) * (y - wy)) / maxdist
    mean = (shades[0] + shades[1] + shades[2] + shades[3]) / 4.0
    for s in range(4):
        out[s] = 0.5 + (shades[s] - mean) * 10.0
    out[4] = mean


cdef class WorldCore(CompiledCore):
    """A robot world's state: its objects, robots, tables and generator; the environments'
    cores below add their sensors and rewards."""

    cdef Obj objs[MAXOBJ]
    cdef Robot robots[2]
    cdef public int nobj, nrob
    cdef public double worldx, worldy
    cdef public Tables tables
    cdef public Taus2 rng
    cdef public int step_count

    def __init__(self, double worldx, double worldy, list objects, list robots, Tables tables):
        self.worldx, self.worldy, self.tables = worldx, worldy, tables
        self.rng = Taus2(0)
        self.step_count = 0
        self.set_objects(objects)
        self.set_robots(robots)

    def set_objects(self, list objects):
        """``objects``: :class:`xenvs.er.world.EnvObject` (walls and cylinders)."""
        if len(objects) > MAXOBJ:
            raise ValueError(f"at most {MAXOBJ} objects, got {len(objects)}")
        self.nobj = len(objects)
        cdef int i
        for i, ob in enumerate(objects):
            self.objs[i].kind, self.objs[i].x, self.objs[i].y = ob.kind, ob.x, ob.y
            self.objs[i].x2, self.objs[i].y2, self.objs[i].r = ob.x2, ob.y2, ob.r

    def set_robots(self, list robots):
        """``robots``: :class:`xenvs.er.world.Robot` (one or two)."""
        if not 1 <= len(robots) <= 2:
            raise ValueError(f"one or two robots, got {len(robots)}")
        self.nrob = len(robots)
        cdef int i
        for i, ro in enumerate(robots):
            self.robots[i].idn, self.robots[i].wheels = ro.idn, ro.wheels
            self.robots[i].x, self.robots[i].y, self.robots[i].dir = ro.x, ro.y, ro.dir
            self.robots[i].left, self.robots[i].right = ro.left, ro.right
            self.robots[i].dx, self.robots[i].dy = ro.dx, ro.dy
            self.robots[i].radius, self.robots[i].axle = ro.radius, ro.axle
            self.robots[i].max_speed = ro.max_speed

    def get_objects(self):
        from .world import EnvObject

        return [EnvObject(self.objs[i].kind, self.objs[i].x, self.objs[i].y, self.objs[i].x2,
                          self.objs[i].y2, self.objs[i].r) for i in range(self.nobj)]

    def get_robots(self):
        from .world import Robot, body_of

        out = []
        for i in range(self.nrob):
            r = self.robots[i]
            out.append(Robot(r.idn, body_of(r.radius), r.x, r.y, r.dir, r.left, r.right, r.dx,
                             r.dy, r.wheels, r.max_speed))
        return out

    def infrared(self, int i):
        """Robot ``i``'s eight infrared readings now (float32)."""
        cdef cnp.ndarray out = _vector(8)
        infrared(&self.robots[i], self.objs, self.nobj, self.robots, self.nrob, self.tables,
                 <float *>cnp.PyArray_DATA(out))
        return out

    def camera(self, int i):
        """Robot ``i``'s camera now: (eight sectors, blob, angle to the other, distance)."""
        cdef double sectors[8]
        cdef double blob, angle, dist
        camera(&self.robots[i], self.robots, self.nrob, sectors, &blob, &angle, &dist)
        return np.array([sectors[s] for s in range(8)]), blob, angle, dist

    def __reduce__(self):
        state = (self.rng, self.step_count) + self._extra()
        return (_world_from, (type(self), self._args(), state))

    def _args(self):
        return (self.worldx, self.worldy, self.get_objects(), self.get_robots(), self.tables)

    def _extra(self):
        return ()

    def _restore(self, state):
        self.rng, self.step_count = state[0], state[1]


def _world_from(cls, args, state):
    core = cls(*args)
    core._restore(state)
    return core


cdef class DiscrimCore(WorldCore):
    """ErDiscrim's reset and step (:mod:`xenvs.er.discrim`)."""

    cdef float sensors[8]

    def __init__(self, double worldx, double worldy, list objects, list robots, Tables tables):
        WorldCore.__init__(self, worldx, worldy, objects, robots, tables)
        self.nobs, self.nact = 8, 2

    cdef int _obs_into(self, float *o) except -1:
        infrared(&self.robots[0], self.objs, self.nobj, self.robots, 0, self.tables, self.sensors)
        cdef int s
        for s in range(8):
            o[s] = <float>(<double>self.sensors[s] + self.rng.gaussian(0.03))
        return 0

    def last_sensors(self):
        return np.array([self.sensors[s] for s in range(8)], dtype=np.float32)

    cdef int c_reset(self, object seed, float *obs) except -1:
        if seed is not None:
            self.rng.set(seed)
        cdef Robot *ro = &self.robots[0]
        self.objs[0].x = self.rng.flat(100.0, self.worldx - 100.0)
        self.objs[0].y = self.rng.flat(100.0, self.worldy / 2.0)
        ro.dir = self.rng.flat(0.0, PI2)
        ro.x = self.worldx * 0.5 + self.rng.flat(-50, 50)
        ro.y = self.worldy * 0.8 + self.rng.flat(-50, 50)
        return self._obs_into(obs)

    cdef int c_step(self, const float *action, float *obs, double *reward) except -1:
        cdef Robot *ro = &self.robots[0]
        cdef bint done = move(ro, action[0], action[1], self.objs, self.nobj, self.robots, 0) != 0
        self._obs_into(obs)
        cdef double dx, dy
        reward[0] = 0.0
        if not done:
            dx = self.objs[0].x - ro.x
            dy = self.objs[0].y - ro.y
            if sqrt(dx * dx + dy * dy) < ro.radius + self.objs[0].r + 60:
                reward[0] = 1.0
        return 1 if done else 0


cdef class PairCore(WorldCore):
    """What the two marXbot worlds share: the time sensor's horizon and their observation
    of infrared, camera, ground, time and bias (the stay-behind game adds the other's
    camera view)."""

    cdef public int steps_max
    cdef public bint other_view
    cdef double seen_angle0, seen_dist

    def __init__(self, double worldx, double worldy, list objects, list robots, Tables tables,
                 int steps_max, bint other_view):
        WorldCore.__init__(self, worldx, worldy, objects, robots, tables)
        self.steps_max, self.other_view = steps_max, other_view

    def _args(self):
        return WorldCore._args(self) + (self.steps_max,)

    cdef cnp.ndarray _obs(self):
        cdef int per = 32 if self.other_view else 24
        cdef cnp.ndarray out = _vector(2 * per)
        cdef float *o = <float *>cnp.PyArray_DATA(out)
        cdef float ir[8]
        cdef double sectors[2][8]
        cdef double blob[2]
        cdef double angle[2]
        cdef double dist[2]
        cdef double gr[5]
        cdef int r, s, k
        for r in range(2):
            camera(&self.robots[r], self.robots, 2, sectors[r], &blob[r], &angle[r], &dist[r])
        self.seen_angle0, self.seen_dist = angle[0], dist[1]
        for r in range(2):
            k = r * per
            infrared(&self.robots[r], self.objs, self.nobj, self.robots, 2, self.tables, ir)
            for s in range(8):
                o[k + s] = ir[s]
            k += 8
            for s in range(8):
                o[k + s] = <float>sectors[r][s]
            k += 8
            o[k] = <float>blob[r]
            k += 1
            if self.other_view:
                for s in range(8):
                    o[k + s] = <float>sectors[1 - r][s]
                k += 8
            ground(&self.robots[r], self.worldx, self.worldy, gr)
            for s in range(5):
                o[k + s] = <float>gr[s]
            k += 5
            o[k] = <float>(<double>self.step_count / <double>self.steps_max)
            o[k + 1] = 1.0
        return out

    def _place(self):
        self.step_count = 0
        self.robots[0].x = self.worldx / 3.0
        self.robots[0].y = self.worldy / 2.0
        self.robots[0].dir = 0.0
        self.robots[1].x = self.worldx / 3.0 * 2.0
        self.robots[1].y = self.worldy / 2.0
        self.robots[1].dir = M_PI


cdef class PredpreyCore(PairCore):
    """ErPredprey's reset and step (:mod:`xenvs.er.predprey`)."""

    def __init__(self, double worldx, double worldy, list objects, list robots, Tables tables,
                 int steps_max, bint other_view=False):
        PairCore.__init__(self, worldx, worldy, objects, robots, tables, steps_max, False)

    def reset(self, seed=None):
        self._place()
        return self._obs()

    def step(self, action):
        cdef cnp.ndarray a = _actions(action, 4)
        cdef const float *p = _data(a)
        self.step_count += 1
        cdef double reward = 0.0
        cdef bint caught = False
        cdef int r
        for r in range(2):
            if move(&self.robots[r], p[2 * r], p[2 * r + 1], self.objs, self.nobj, self.robots, 2) > 0:
                caught = True
                reward = 1.0 - <double>self.step_count / <double>self.steps_max
        return self._obs(), reward, caught


cdef class StaybehindCore(PairCore):
    """ErStaybehind's reset and step (:mod:`xenvs.er.staybehind`)."""

    cdef public bint blocked0, blocked1

    def __init__(self, double worldx, double worldy, list objects, list robots, Tables tables,
                 int steps_max, bint other_view=True):
        PairCore.__init__(self, worldx, worldy, objects, robots, tables, steps_max, True)

    def _extra(self):
        return (self.blocked0, self.blocked1, self.seen_angle0, self.seen_dist)

    def _restore(self, state):
        WorldCore._restore(self, state)
        self.blocked0, self.blocked1, self.seen_angle0, self.seen_dist = state[2:6]

    def reset(self, seed=None):
        if seed is not None:
            self.rng.set(seed)
        self.blocked0 = self.blocked1 = False
        self._place()
        return self._obs()

    def observe(self):
        """What the cameras see now (the reward reads the view before each step)."""
        return self._obs()

    def step(self, action):
        cdef cnp.ndarray a = _actions(action, 4)
        cdef const float *p = _data(a)
        self.step_count += 1
        cdef bint done = False, blocked
        cdef int r
        for r in range(2):
            blocked = self.blocked0 if r == 0 else self.blocked1
            if not blocked and self.rng.flat(0.0, 1.0) < 0.01:
                blocked = True
            if blocked and self.rng.flat(0.0, 1.0) < 0.05:
                blocked = False
            if r == 0:
                self.blocked0 = blocked
            else:
                self.blocked1 = blocked
            if not blocked and move(&self.robots[r], p[2 * r], p[2 * r + 1], self.objs,
                                    self.nobj, self.robots, 2):
                done = True
        cdef double offset = self.robots[0].dir - self.robots[1].dir
        if offset < 0:
            offset += PI2
        cdef double quarter = M_PI / 4.0
        cdef bint behind = (not done and 4 * 85.0 < self.seen_dist < 600.0
                            and (offset < quarter or offset > PI2 - quarter)
                            and (self.seen_angle0 < quarter or self.seen_angle0 > PI2 - quarter))
        return self._obs(), (0.01 if behind else 0.0), done
